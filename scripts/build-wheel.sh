#!/usr/bin/env bash
# Builds the release wheel of the Python package and proves that it installs and runs alone.
#
#     ./scripts/build-wheel.sh            # -> target/wheels/gmsm-VERSION-cp39-abi3-PLATFORM.whl
#
# The wheel is abi3 (one wheel for every CPython >= 3.9, python/pyproject.toml) and built with
# the release profile. It is then installed into a fresh virtualenv outside the repository, with
# cargo and rustc off the PATH, and a short run is made from there: what a user who installs the
# wheel gets. Not part of scripts/test-all.sh (the suite tests the same code built by
# `maturin develop`); run it for a release, or when the packaging changes.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "== maturin build --release"
python3 -m venv "$work/build"
"$work/build/bin/python" -m pip install --quiet "maturin>=1.9.4,<2"
rm -rf target/wheels
# --strip: the release profile's line tables are for profiling here, not for users (9.5 MB -> less).
"$work/build/bin/maturin" build --release --strip --manifest-path python/Cargo.toml --out target/wheels
wheel=$(ls target/wheels/gmsm-*.whl)
case "$wheel" in
    *-cp39-abi3-*) ;;
    *) echo "error: $wheel is not an abi3 wheel for CPython >= 3.9" >&2; exit 1 ;;
esac

echo "== install into a fresh virtualenv, without a Rust toolchain on the PATH"
python3 -m venv "$work/user"
"$work/user/bin/python" -m pip install --quiet "$wheel"
cd "$work"
env -i HOME="$work" PATH="$work/user/bin:/usr/bin:/bin" sh -c '! command -v cargo >/dev/null && ! command -v rustc >/dev/null' \
    || { echo "error: a Rust toolchain is on the test PATH" >&2; exit 1; }
env -i HOME="$work" PATH="$work/user/bin:/usr/bin:/bin" python - <<'EOF'
import gmsm

scene = gmsm.Scene.builtin("spin_up").with_params(t_end=0.5)
res = gmsm.Simulation(scene).run(progress=False)
assert len(res.t) == 101, len(res.t)
tip = res["tip.y_local"]
assert tip.min() < -1e-4, tip.min()  # the beam lags behind the spinning hub
print(f"gmsm from {gmsm.__file__}: spin-up 0-0.5 s in 100 steps, tip deflection {tip.min():.3e} m")
EOF
echo "wheel: $root/$wheel ($(du -h "$root/$wheel" | cut -f1))"
