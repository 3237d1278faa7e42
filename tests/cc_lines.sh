#!/usr/bin/env bash
# Every example states its one-line build command in its top comment; run
# exactly that line (from a scratch copy of the tree's top) and fail if it fails.
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$top/rbc_ib.h" "$tmp/"
cp -r "$top/examples" "$tmp/"
fail=0
for f in "$top"/examples/*.c; do
    line=$(sed -n '1,40p' "$f" | grep -E '^\s*cc ' | head -n1 | sed -E 's/^\s+//')
    if [ -z "$line" ]; then
        echo "cc-line: $(basename "$f") has no 'cc ...' build line in its top comment"; fail=1; continue
    fi
    if (cd "$tmp" && eval "$line") >"$tmp/log" 2>&1; then
        echo "cc-line: ok   $(basename "$f"): $line"
    else
        echo "cc-line: FAIL $(basename "$f"): $line"; cat "$tmp/log"; fail=1
    fi
done
exit $fail
