"""``lerobot-crash push``: share a crash dataset on the Hugging Face Hub through LeRobot's own
``LeRobotDataset.push_to_hub``, with the crash dataset's card and tags.

``--dry_run`` shows what would go up (the files, the tags, the card) without a network. A push that
cannot reach the Hub, or is not allowed to write there, fails with a message that says which, and
leaves the local dataset as it was. Tokens are never printed.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass
from pathlib import Path

import draccus
import httpx
from huggingface_hub import constants
from huggingface_hub.utils import filter_repo_objects
from huggingface_hub.utils._paths import DEFAULT_IGNORE_PATTERNS

from lerobot_crash.datasets.card import LICENSE, card_kwargs, card_tags, summarize


@dataclass
class PushConfig:
    # The crash dataset's local root.
    root: Path | None = None
    # The Hub dataset repository to create or update: USER/NAME.
    repo_id: str | None = None
    # Create the repository as private.
    private: bool = False
    # Upload the videos too (false: metadata and labels only).
    push_videos: bool = True
    # Show the files, tags and card that would be pushed, and push nothing.
    dry_run: bool = False


class PushError(RuntimeError):
    """The push did not happen; the message says why and what to do."""


_REPO_ID = re.compile(r"^[A-Za-z0-9][\w.-]*/[A-Za-z0-9][\w.-]*$")
_TOKEN = re.compile(r"hf_[A-Za-z0-9]{10,}")


def _ignore_patterns(push_videos: bool) -> list[str]:
    """What LeRobot's push_to_hub leaves out (image staging, and videos when asked), plus what
    huggingface_hub's upload_folder always leaves out (.git, its cache)."""
    return ["images/", *([] if push_videos else ["videos/"]), *DEFAULT_IGNORE_PATTERNS]


@dataclass(frozen=True)
class PushPlan:
    repo_id: str
    files: list[str]  # paths relative to the root, as they will be in the repository
    size_bytes: int
    tags: list[str]
    card: str  # the README the Hub will show


def plan(root: Path, repo_id: str, push_videos: bool = True) -> PushPlan:
    """What a push of ``root`` to ``repo_id`` uploads; raises PushError for what would fail locally."""
    from lerobot.datasets.io_utils import load_info
    from lerobot.datasets.utils import create_lerobot_dataset_card

    root = Path(root)
    if not _REPO_ID.match(repo_id or ""):
        raise PushError(f"--repo_id must be USER/NAME (letters, digits, '-', '_', '.'), got {repo_id!r}")
    if not (root / "meta" / "info.json").is_file():
        raise PushError(f"{root} is not a LeRobot dataset (no meta/info.json)")
    try:
        summary = summarize(root)
    except ValueError as exc:
        raise PushError(str(exc)) from exc
    every = sorted(p.relative_to(root).as_posix() for p in root.rglob("*") if p.is_file())
    files = list(filter_repo_objects(every, ignore_patterns=_ignore_patterns(push_videos)))
    tags = card_tags(summary)
    card = create_lerobot_dataset_card(tags=tags, dataset_info=load_info(root), repo_id=repo_id,
                                       license=LICENSE, **card_kwargs(summary, repo_id))
    return PushPlan(repo_id, files, sum((root / f).stat().st_size for f in files), ["LeRobot", *tags], str(card))


def _explain(exc: Exception, repo_id: str) -> str:
    from huggingface_hub.errors import HfHubHTTPError, LocalTokenNotFoundError, OfflineModeIsEnabled

    status = getattr(getattr(exc, "response", None), "status_code", None)
    if isinstance(exc, OfflineModeIsEnabled):
        why = "offline mode is on (HF_HUB_OFFLINE is set): unset it to push"
    elif isinstance(exc, LocalTokenNotFoundError) or status in (401, 403):
        why = (f"the Hub refused the upload ({status or 'no token'}): log in with write access "
               f"(`hf auth login`, or set HF_TOKEN) and check that you may write to {repo_id}")
    elif isinstance(exc, HfHubHTTPError):
        why = f"the Hub answered {status}: {exc}"
    else:
        why = f"cannot reach the Hub at {constants.ENDPOINT} ({type(exc).__name__}: {exc}); check the network"
    return _TOKEN.sub("hf_***", why)


def push(cfg: PushConfig) -> PushPlan:
    """Push (or, with ``dry_run``, only plan) ``cfg.root`` to ``cfg.repo_id``."""
    if cfg.root is None:
        raise PushError("--root is required: the crash dataset to push")
    the_plan = plan(cfg.root, cfg.repo_id, cfg.push_videos)
    if cfg.dry_run:
        return the_plan
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    summary = summarize(cfg.root)
    dataset = LeRobotDataset(cfg.repo_id, root=cfg.root)
    try:
        dataset.push_to_hub(tags=card_tags(summary), license=LICENSE, private=cfg.private,
                            push_videos=cfg.push_videos, **card_kwargs(summary, cfg.repo_id))
    except (OSError, httpx.HTTPError) as exc:  # network, offline mode, missing token, HTTP errors
        raise PushError(f"{cfg.repo_id} was not pushed: {_explain(exc, cfg.repo_id)}. "
                        f"Nothing was changed in {cfg.root}.") from None
    return the_plan


def main(argv: list[str] | None = None) -> int:
    try:
        cfg = draccus.parse(PushConfig, args=sys.argv[1:] if argv is None else argv)
        result = push(cfg)
    except PushError as exc:
        print(f"lerobot-crash push: {exc}", file=sys.stderr)
        return 1
    size = f"{result.size_bytes / 1e6:.1f} MB"
    if cfg.dry_run:
        print(f"would push {cfg.root} to {constants.ENDPOINT}/datasets/{result.repo_id}: {len(result.files)} files, "
              f"{size}; tags: {', '.join(result.tags)}\n")
        print("\n".join(f"  {f}" for f in result.files))
        print("\nREADME.md (the dataset card):\n")
        print(result.card)
    else:
        print(f"pushed {cfg.root} to {constants.ENDPOINT}/datasets/{result.repo_id} ({len(result.files)} files, {size})")
    return 0
