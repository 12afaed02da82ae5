#!/bin/sh
# The tree is clang-format clean (the repository's .clang-format): what `./dev format` makes it.
# Lists the tracked C++ files with git, or every .cc/.h outside build folders without it.
set -eu
cd "$1"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  files=$(git ls-files '*.cc' '*.h')
else
  files=$(find compiler runtime cli tests bench -name '*.cc' -o -name '*.h')
fi
# shellcheck disable=SC2086
if ! clang-format --dry-run --Werror $files; then
  echo "format_check: run ./dev format" >&2
  exit 1
fi
