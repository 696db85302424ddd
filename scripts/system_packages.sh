#!/usr/bin/env bash
# Installs, with apt, the system libraries the project needs when they are missing:
# Mesa for MuJoCo's headless rendering (EGL, and OSMesa as a fallback), and the FFmpeg libraries
# that torchcodec (LeRobot's video decoder) loads.
set -euo pipefail

declare -A needs=(
  [libEGL.so.1]="libegl1 libegl-mesa0 libgl1-mesa-dri"
  [libOpenGL.so.0]="libopengl0"
  [libOSMesa.so]="libosmesa6"
  [libavcodec.so]="ffmpeg"
)
installed=$(ldconfig -p)
missing=()
for lib in "${!needs[@]}"; do
  if ! grep -q "$lib" <<<"$installed"; then
    missing+=(${needs[$lib]})
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "system packages: installing ${missing[*]} (headless rendering, video decoding)"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then sudo="sudo"; else
    echo "not root and no sudo: run  apt-get install ${missing[*]}  as root, then again" >&2; exit 1
  fi
fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
echo "system packages: done"
