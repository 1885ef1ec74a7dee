#!/usr/bin/env bash
# scripts/install-deps.sh's groups, without installing anything: every package in exactly one group
# (and the check catches one put in two), all = the union of the groups, no argument = all, and an
# unknown group refused with exit 2 naming the groups.
#   tests/scripts/test_install_deps.sh SOURCE_DIR
set -euo pipefail
script="$1/scripts/install-deps.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "test_install_deps: $*" >&2; exit 1; }

bash "$script" --check || fail "--check failed on the script itself"

# A package put into a second group: the check names it and both groups.
sed 's/^  libfuzzer-14-dev /  libfuzzer-14-dev cmake /' "$script" > "$work/two.sh"
grep -q 'libfuzzer-14-dev cmake' "$work/two.sh" || fail "the test could not plant its duplicate"
if bash "$work/two.sh" --check 2> "$work/err"; then fail "--check passed a package in two groups"; fi
grep -q 'cmake is in two groups, build and fuzz' "$work/err" || fail "--check did not name the duplicate: $(cat "$work/err")"

# all, and no argument, are the union of the groups.
groups=$(sed -n 's/^groups=(\(.*\))$/\1/p' "$script")
[ -n "$groups" ] || fail "no groups=(...) line in $script"
for g in $groups; do bash "$script" --list "$g"; done | sort -u > "$work/union"
bash "$script" --list all | sort > "$work/all"
bash "$script" --list | sort > "$work/none"
cmp -s "$work/union" "$work/all" || fail "--list all differs from the union of the groups: $(diff "$work/union" "$work/all")"
cmp -s "$work/all" "$work/none" || fail "no argument is not all"
[ "$(sort -u "$work/all" | wc -l)" -eq "$(wc -l < "$work/all")" ] || fail "--list all lists a package twice"
grep -qx libmujoco-dev "$work/all" || fail "all lacks libmujoco-dev"
# A group brings the groups it needs: fuzz brings clang (sanitize's), test brings chromium (browser's).
# (Lists read whole first: grep -q stopping early would break the pipe under pipefail.)
bash "$script" --list fuzz > "$work/fuzz"
bash "$script" --list test > "$work/test"
grep -qx clang "$work/fuzz" || fail "fuzz does not bring clang"
grep -qx chromium "$work/test" || fail "test does not bring chromium"

# An unknown group: exit 2, the groups named, nothing installed.
status=0
bash "$script" build nonsense 2> "$work/err" || status=$?
[ "$status" -eq 2 ] || fail "an unknown group exited with $status, not 2"
grep -q "unknown group 'nonsense' (groups: $groups all)" "$work/err" || fail "unexpected message: $(cat "$work/err")"
echo "test_install_deps: $(wc -l < "$work/all") packages in $(echo $groups | wc -w) groups, each in one"
