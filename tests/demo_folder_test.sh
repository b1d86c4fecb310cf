#!/usr/bin/env bash
# tools/demo empties its output folder: it must refuse a folder it did not
# make (issue 15: `tools/demo ~` would have emptied a home folder), before it
# installs or builds anything.
#   demo_folder_test.sh SOURCE_DIR
set -u
demo=$1/tools/demo
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A folder with someone's files: refused with exit 2 and one line, nothing deleted.
mkdir -p "$tmp/home/docs" && echo keep >"$tmp/home/notes.txt" && echo keep >"$tmp/home/docs/a.txt"
"$demo" --prepare-only "$tmp/home" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "non-empty foreign folder: exit $rc, expected 2"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || { cat "$tmp/err"; fail "non-empty foreign folder: not one line"; }
grep -q "is not empty and was not made by tools/demo" "$tmp/err" || { cat "$tmp/err"; fail "message"; }
[ -f "$tmp/home/notes.txt" ] && [ -f "$tmp/home/docs/a.txt" ] || fail "files were deleted"
# The real demo (no --prepare-only) refuses it too, before setup runs.
"$demo" "$tmp/home" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] || fail "demo on a foreign folder: exit $rc, expected 2"
grep -q "\[setup\]" "$tmp/out" && fail "setup ran before the refusal"
[ -f "$tmp/home/notes.txt" ] || fail "files were deleted by the demo"
# Hidden files count: a folder holding only a dot file is not empty.
mkdir "$tmp/dot" && echo x >"$tmp/dot/.profile"
"$demo" --prepare-only "$tmp/dot" 2>/dev/null && fail "a folder with only a dot file was taken"
[ -f "$tmp/dot/.profile" ] || fail ".profile deleted"
# A file, and a link to a folder, are refused.
echo x >"$tmp/file"
"$demo" --prepare-only "$tmp/file" 2>/dev/null && fail "a file was taken"
[ -f "$tmp/file" ] || fail "file deleted"
ln -s "$tmp/home" "$tmp/link"
"$demo" --prepare-only "$tmp/link" 2>/dev/null && fail "a link was taken"
[ -f "$tmp/home/notes.txt" ] || fail "files deleted through the link"

# A new folder, and an empty one, are made and marked.
"$demo" --prepare-only "$tmp/new/demo" || fail "new folder refused"
[ -f "$tmp/new/demo/.cmdhub-demo" ] || fail "no marker in the new folder"
mkdir "$tmp/empty"
"$demo" --prepare-only "$tmp/empty" || fail "empty folder refused"
[ -f "$tmp/empty/.cmdhub-demo" ] || fail "no marker in the empty folder"
# A folder the demo made is emptied again (the old output goes), and stays marked.
echo old >"$tmp/new/demo/town.cmd.h5"
"$demo" --prepare-only "$tmp/new/demo" || fail "the demo's own folder refused"
[ ! -e "$tmp/new/demo/town.cmd.h5" ] || fail "old output kept"
[ -f "$tmp/new/demo/.cmdhub-demo" ] || fail "marker gone"
echo PASS
