#!/usr/bin/env bash
# Follows README.md literally in a fresh clone (issue 6): clones the checkout's committed
# HEAD into a temporary folder, runs the README's main-job command there (the first sh
# block of "## Two commands": `./setup.sh && build/workflows/workflow run ...`), and checks
# that it exits 0, ends by printing where its outputs, figures and logs are, and that every
# figure it lists exists and is a PNG, including the quickstart's figures of each kind.
# setup.sh installs missing Debian packages with apt-get; where one is missing the test is
# skipped (exit 77) rather than installing it. The second command (the test run) is checked
# by listing the tests it would run (`-N`), not by running them.
#   tests/workflows/readme_fresh_clone.sh SOURCE_DIR WORK_DIR
set -uo pipefail
src=$(cd "$1" && pwd)
work=$2
fail() { echo "FAIL: $*" >&2; exit 1; }

# The two commands, as README.md states them.
section=$(awk '/^## Two commands/{on=1; next} /^## /{on=0} on' "$src/README.md")
blocks=$(printf '%s\n' "$section" |
  awk '/^```sh/{n++; on=1; next} /^```/{on=0; next} on{print n "\t" $0}')
main_job=$(printf '%s\n' "$blocks" | awk -F'\t' '$1==1{print $2}' | sed '/^$/d')
test_cmd=$(printf '%s\n' "$blocks" | awk -F'\t' '$1==2{print $2}' | sed '/^$/d')
[ -n "$main_job" ] || fail "README.md: no sh block under '## Two commands'"
[ -n "$test_cmd" ] || fail "README.md: no second sh block (the test command)"
[ "$(printf '%s\n' "$main_job" | wc -l)" -eq 1 ] || fail "main job is not one command: $main_job"
echo "main job: $main_job"
echo "tests:    $test_cmd"
case $main_job in ./setup.sh*) ;; *) fail "the main job does not start with ./setup.sh" ;; esac

# setup.sh's packages must all be installed: the test never runs apt-get.
packages=$(sed -n '/^PACKAGES=(/,/^)/p' "$src/setup.sh" | sed '1d;$d')
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "SKIP: Debian packages missing:$missing (setup.sh would install them)"
  exit 77
fi

rm -rf "$work"
mkdir -p "$work"
git clone -q "$src" "$work/clone" || fail "git clone $src"
cd "$work/clone"
echo "clone of $(git log -1 --format='%h %s')"
start=$(date +%s)
sh -c "$main_job" >"$work/main_job.out" 2>"$work/main_job.err"
status=$?
end=$(date +%s)
echo "main job: exit $status after $((end - start)) s (setup + build + quickstart)"
tail -40 "$work/main_job.out"
if [ $status -ne 0 ]; then
  tail -40 "$work/main_job.err" >&2
  fail "the main job exited with status $status"
fi
out="$work/main_job.out"

# It ends by printing where its stage folders, figures and logs are.
grep -q '^outputs:$' "$out" || fail "no 'outputs:' list"
grep -q '^figures:$' "$out" || fail "no 'figures:' list"
last=$(tail -1 "$out")
case $last in "logs: "*) ;; *) fail "last line is not 'logs: DIR': $last" ;; esac
[ -d "${last#logs: }" ] || fail "log folder ${last#logs: } does not exist"
grep -Eq '^  [a-z_]+ +(ran|skipped \(up to date\)) ' "$out" || fail "no stage listed as ran"
if grep -Eq '^  [a-z_]+ +(FAILED|not run)' "$out"; then fail "a stage failed or did not run"; fi

# Every listed figure exists and is a PNG; the quickstart's kinds are all there.
figures=$(awk '/^figures:$/{on=1; next} /^[a-z]/{on=0} on{print $1}' "$out")
[ -n "$figures" ] || fail "no figures listed"
for f in $figures; do
  [ -f "$f" ] || fail "listed figure $f does not exist"
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$f is not a PNG"
  [ "$(stat -c %s "$f")" -gt 5000 ] || fail "$f is almost empty"
done
for want in frac_figure/fractures.png frac_figure/fields.png frac_figure/wellbore.png \
  frac_figure/events.png map_figure/grid.png darcy_figure/production.png \
  enkf/figures/fans_mapped.png enkf/figures/ln_k_mapped.png; do
  printf '%s\n' "$figures" | grep -q "/$want\$" || fail "figure $want not listed"
done
echo "figures: $(printf '%s\n' "$figures" | wc -l) PNG files, all present"

# The test command finds the tests in the build the main job made.
n=$(sh -c "$test_cmd -N" 2>&1 | sed -n 's/^Total Tests: //p')
[ -n "$n" ] && [ "$n" -gt 0 ] || fail "'$test_cmd -N' lists no tests"
echo "test command: $n tests (listed with -N, not run here)"
rm -rf "$work"
echo PASS
