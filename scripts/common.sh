# Shared by the scripts (serve, test, e2e, bench, cli-outputs, slurm/test): install what is
# missing, skip what is there; build or find scatter; serve the built page.
# Every install is idempotent: a second run on the same machine installs nothing.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="$HOME/.cargo/bin:$PATH"
TRUNK_VERSION="0.21.14"

say() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

# The wasm-bindgen version that Cargo.lock pins; the CLI must match it exactly.
locked_wasm_bindgen() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' "$ROOT/Cargo.lock"
}

ensure_wasm_target() {
  if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    say "adding the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown
  fi
}

# `cargo install` builds a tool in its own release profile; trunk's asks for fat LTO and one
# codegen unit, which on two cores takes most of the install's time and buys a dev tool nothing.
# These settings (a config's, so they override the package's manifest) keep opt-level 3.
quick_install() {
  CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 cargo install "$@"
}

ensure_trunk() {
  if [ "$(trunk --version 2>/dev/null || true)" != "trunk $TRUNK_VERSION" ]; then
    say "installing trunk $TRUNK_VERSION (about 10 minutes on 2 cores)"
    # trunk 0.22 needs a newer rustc than this toolchain. Without the default `update_check`
    # feature: trunk never downloads (Trunk.toml says offline), nor asks for a newer version.
    quick_install --locked trunk --version "$TRUNK_VERSION" --no-default-features --features rustls
  fi
}

ensure_wasm_bindgen() {
  local want
  want="$(locked_wasm_bindgen)"
  if ! grep -q "wasm_bindgen = \"$want\"" "$ROOT/Trunk.toml"; then
    echo "Trunk.toml [tools] must name wasm_bindgen = \"$want\", the version in Cargo.lock" >&2
    exit 1
  fi
  if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen $want" ]; then
    say "installing wasm-bindgen-cli $want (about 5 minutes on 2 cores)"
    # Not --locked: one of its locked dependencies is missing from the registry.
    quick_install wasm-bindgen-cli --version "$want"
  fi
}

# Debian's packages the checks need, each named by a command it brings: chromium and
# chromedriver (the browser tests), slurmctld and munged (the cluster test), node and npm (the
# e2e driver). One apt-get for all that are missing.
DEBIAN_PACKAGES=(chromium:chromium chromium-driver:chromedriver slurm-wlm:slurmctld
  munge:munged nodejs:node npm:npm)

missing_debian_packages() {
  local entry
  for entry in "${DEBIAN_PACKAGES[@]}"; do
    command -v "${entry#*:}" >/dev/null || printf '%s\n' "${entry%%:*}"
  done
}

ensure_debian_packages() {
  local missing
  missing="$(missing_debian_packages | tr '\n' ' ')"
  if [ -n "${missing// /}" ]; then
    say "installing Debian's $missing"
    as_root apt-get update -qq
    # shellcheck disable=SC2086
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
  fi
}

# ensure_debian_packages in the background, its output in $1: apt waits on the network and the
# disk while cargo builds on the cores. wait_debian_packages waits for it and fails as it did.
start_debian_packages() {
  debian_log="$1"
  ensure_debian_packages >"$debian_log" 2>&1 &
  debian_pid=$!
}

wait_debian_packages() {
  if [ -n "${debian_pid:-}" ]; then
    if ! wait "$debian_pid"; then
      cat "$debian_log" >&2
      echo "installing Debian's packages failed" >&2
      return 1
    fi
    debian_pid=""
  fi
}

ensure_chromium() {
  ensure_debian_packages
}

ensure_node_packages() {
  local want have
  want="$(node -p "require('$ROOT/tests/e2e/package.json').dependencies['playwright-core']")"
  have="$(node -p "try { require('$ROOT/tests/e2e/node_modules/playwright-core/package.json').version } catch (e) { '' }")"
  if [ "$have" != "$want" ]; then
    say "installing playwright-core $want (no browser download: it drives Debian's chromium)"
    (cd "$ROOT/tests/e2e" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
  fi
}

# The Python package's tests run in this virtual environment, with these tools from Python's
# registry (pip waits on the network only once: it keeps its downloads).
PY_VENV="$ROOT/target/py-venv"
PY_TOOLS=("maturin==1.16.0" "pytest==9.2.0" numpy pandas tqdm)

ensure_python_venv() {
  [ -x "$PY_VENV/bin/python" ] || python3 -m venv "$PY_VENV"
  if ! "$PY_VENV/bin/python" -c 'import numpy, pandas, tqdm, pytest' 2>/dev/null ||
    [ "$("$PY_VENV/bin/maturin" --version 2>/dev/null || true)" != "maturin 1.16.0" ]; then
    say "installing ${PY_TOOLS[*]} into target/py-venv"
    "$PY_VENV/bin/pip" install -q "${PY_TOOLS[@]}"
  fi
}

# Builds the Python package's wheel (python/, with maturin) in the dev profile, which gives the
# same bits as release in about half the build time, into target/wheels; prints its path.
build_python_wheel() {
  local wheels="$ROOT/target/wheels"
  rm -rf "$wheels"
  PATH="$PY_VENV/bin:$PATH" maturin build -q --profile dev --locked \
    --manifest-path "$ROOT/python/Cargo.toml" --out "$wheels" >&2
  ls "$wheels"/snake_scatter-*.whl
}

# Copies the `scatter` the checks run to $1: $SCATTER_BIN if it is set (scripts/test passes
# the one `cargo test` has just built, so that no check builds it again with the features of
# scatter alone), else one built here in $SCATTER_PROFILE (release unless it says dev). A copy,
# so that another build into the same target directory cannot swap it mid-run.
copy_scatter() {
  local from="${SCATTER_BIN:-}"
  if [ -z "$from" ]; then
    local profile="${SCATTER_PROFILE:-release}" dir
    cargo build -q --profile "$profile" -p scatter --locked
    [ "$profile" = dev ] && dir=debug || dir="$profile"
    from="${CARGO_TARGET_DIR:-$ROOT/target}/$dir/scatter"
  fi
  install -m 755 "$from" "$1"
}

# Serves target/dist (or the folder given) on a free loopback port and waits until it
# answers; sets $port and $server (the server's pid, for the caller to kill).
serve_dist() {
  port="$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
  python3 -m http.server --bind 127.0.0.1 --directory "${1:-$ROOT/target/dist}" "$port" >/dev/null 2>&1 &
  server=$!
  for _ in $(seq 50); do
    python3 -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:$port/')" 2>/dev/null && return
    sleep 0.1
  done
}
