#!/usr/bin/env bash
# System packages beyond Python 3.11/pip/venv: EGL and Mesa's drivers, with which MuJoCo renders
# rollout pictures headless (MUJOCO_GL=egl; OSMesa does not render on these machines), and Chromium,
# in which the tests open the leaderboard page (through Playwright, pointed at /usr/bin/chromium), and
# the PostgreSQL server, which the store's tests start (on 127.0.0.1, as the postgres user) and stop,
# and libseccomp, with which the sandbox closes the network to plugin processes (Debian has it already).
# Idempotent; installs through apt-get only what is missing (needs root, or run it with sudo).
set -euo pipefail
PACKAGES=(libegl1 libegl-mesa0 libgl1-mesa-dri libgles2 chromium postgresql libseccomp2)
missing=()
for p in "${PACKAGES[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  echo "installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi
