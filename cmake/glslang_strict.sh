#!/bin/sh
# Runs glslangValidator and fails on any warning as well as on errors (glslang has no -Werror).
out=$("$@" 2>&1)
rc=$?
if [ $rc -ne 0 ] || printf '%s\n' "$out" | grep -q "WARNING"; then
    printf '%s\n' "$out" >&2
    [ $rc -ne 0 ] && exit $rc
    exit 1
fi
exit 0
