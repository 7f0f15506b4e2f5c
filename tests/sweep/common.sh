# Sourced by the sweep tests as `source common.sh MDPO WORK`: the repository root, MDPO exported
# for scripts/sweep, WORK made empty, and the helpers sweep and fail.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
export MDPO=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
sweep() { "$root/scripts/sweep" "$@"; }
fail() { echo "FAIL: $*"; exit 1; }
