#!/usr/bin/env bash
# Tests the layer and function-length checks of scripts/lib/arch.py on small fake src/ trees in a temp dir: a lower
# module that imports a higher one must fail it (exit 1, naming both), a downward import must
# pass. Prints "N passed, N failed".
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
arch="$here/../../scripts/lib/arch.py"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

# tree NAME FILE=CONTENT...: a fresh fake src/ under $tmp/NAME
tree() {
    local root="$tmp/$1/src" spec
    shift
    mkdir -p "$root"
    for spec in "$@"; do
        mkdir -p "$root/$(dirname "${spec%%=*}")"
        printf '%s\n' "${spec#*=}" >"$root/${spec%%=*}"
    done
}

# expect NAME WANT_RC [TEXT the output must contain]
expect() {
    local name="$1" want="$2" text="${3:-}" out rc
    out="$(GUIDEWAY_ARCH_SRC="$tmp/$name/src" python3 "$arch" check ${MODE:---layers} 2>&1)"
    rc=$?
    if [[ $rc -eq $want && ( -z $text || $out == *"$text"* ) ]]; then
        passed=$((passed + 1))
        echo "ok   $name"
    else
        failed=$((failed + 1))
        echo "FAIL $name: wanted rc=$want ${text:+and \"$text\"}, got rc=$rc: $out"
    fi
}

tree downward "lib.rs=pub mod model; pub mod elements;" \
    "model/mod.rs=pub struct Node;" \
    "elements/mod.rs=use crate::model::Node;"
expect downward 0 "arch: ok"

tree back_edge "lib.rs=pub mod model; pub mod elements;" \
    "model/mod.rs=pub fn f() { crate::elements::g() }" \
    "elements/mod.rs=pub fn g() {}"
expect back_edge 1 "model (layer 2) uses elements (layer 4): src/model/mod.rs"

tree grouped_use "lib.rs=pub mod system; pub mod sim;" \
    "system/mod.rs=use crate::{error::Error, sim::InputValue};" \
    "sim.rs=pub struct InputValue;" \
    "error.rs=pub struct Error;"
expect grouped_use 1 "system (layer 5) uses sim (layer 8)"

tree same_layer "lib.rs=pub mod guideway; pub mod dofs;" \
    "guideway/mod.rs=use crate::dofs::DofMap;" \
    "dofs.rs=pub struct DofMap;"
expect same_layer 1 "guideway (layer 3) uses dofs (layer 3)"

# A mention in a comment or a string is not an import.
tree comment_only "lib.rs=pub mod model; pub mod output;" \
    "model/mod.rs=// see crate::output::plot_files
pub const S: &str = \"crate::output\";" \
    "output/mod.rs=pub fn plot_files() {}"
expect comment_only 0 "arch: ok"

# A test module may use any layer to build its case.
tree test_module "lib.rs=pub mod model; pub mod system;" \
    "model/mod.rs=pub fn f() {}
#[cfg(test)]
mod tests {
    use crate::system::System;
}" \
    "system/mod.rs=pub struct System;"
expect test_module 0 "arch: ok"

# Function length: 121 lines fail, unless a `// long: REASON` comment sits above the fn.
body="$(for i in $(seq 1 119); do echo "    let _x$i = $i;"; done)"
tree long_fn "lib.rs=pub mod model;" "model/mod.rs=pub fn f() {
$body
}"
MODE=--long expect long_fn 1 "fn f is 121 lines (over 120)"
tree long_fn_reason "lib.rs=pub mod model;" "model/mod.rs=// long: one table, read top to bottom
pub fn f() {
$body
}"
MODE=--long expect long_fn_reason 0 "arch: ok"
tree short_fn "lib.rs=pub mod model;" "model/mod.rs=pub fn f() {
$(echo "$body" | tail -n 118)
}"
MODE=--long expect short_fn 0 "arch: ok"

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
