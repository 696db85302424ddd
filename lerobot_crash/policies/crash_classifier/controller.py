"""Algorithm 2 of the paper ("Policy for flying indoor"), one frame at a time for a batch of drones.

Per frame, from P(L), P(S), P(R) (the network on the left crop, the full image and the right crop):
- P(S) > alpha: fly forward at beta, yaw = yaw_gain * (P(L) - P(R)), toward the safer side;
- otherwise stop and turn in place at turn_rate, right if P(R) > P(L) else left, and keep turning
  that way, whatever P(L) and P(R) say, until P(S) > alpha again (the paper's inner loop watches
  only P(S)). Then it flies forward in that same frame.

Yaw follows REP-103 (DESIGN.md): positive turns left, so a safer right side gives a negative yaw.
"""

from __future__ import annotations

import torch
from torch import Tensor

LEFT, RIGHT = 1.0, -1.0  # the sign of the in-place yaw command


class ThreeCropController:
    """Algorithm 2, vectorised: (B, 3) probabilities -> (B, 4) actions [x.vel, y.vel, z.vel, yaw.vel].

    Keeps each drone's turning direction (0 while flying forward) until `reset()`.
    """

    def __init__(self, alpha: float, beta: float, yaw_gain: float, turn_rate: float):
        self.alpha, self.beta, self.yaw_gain, self.turn_rate = alpha, beta, yaw_gain, turn_rate
        self.turning: Tensor | None = None

    def reset(self) -> None:
        self.turning = None

    def __call__(self, probabilities: Tensor) -> Tensor:
        if probabilities.ndim != 2 or probabilities.shape[1] != 3:
            raise ValueError(f"expected (batch, 3) probabilities P(L), P(S), P(R); got {tuple(probabilities.shape)}")
        p_left, p_straight, p_right = probabilities.unbind(dim=1)
        if self.turning is None:
            self.turning = torch.zeros_like(p_straight)
        elif self.turning.shape != p_straight.shape:
            raise ValueError(
                f"the controller holds the state of {self.turning.shape[0]} drones but got "
                f"{p_straight.shape[0]}; call reset() when the batch of environments changes."
            )
        forward = p_straight > self.alpha
        side = torch.where(p_right > p_left, RIGHT, LEFT).to(p_straight.dtype)
        self.turning = torch.where(forward, 0.0, torch.where(self.turning != 0.0, self.turning, side))
        zero = torch.zeros_like(p_straight)
        x_vel = torch.where(forward, self.beta, zero)
        yaw_vel = torch.where(
            forward,
            (self.yaw_gain * (p_left - p_right)).clamp(-1.0, 1.0),
            self.turning * self.turn_rate,
        )
        return torch.stack([x_vel, zero, zero, yaw_vel], dim=1)
