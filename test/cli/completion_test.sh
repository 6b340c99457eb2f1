#!/usr/bin/env bash
# Bash completion (terrastat --completion bash, installed as
# share/bash-completion/completions/terrastat): every command that `terrastat --help` lists
# is completed, and for every command every option its own --help text names; options are
# offered only to their command; a file name follows a valued option. The lists come from
# the help texts, independently of the tables the script is generated from.
# Usage: completion_test.sh TERRASTAT COMPLETION_FILE
set -uo pipefail
T=$1
F=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

# The build's file is the generator's current output (so the installed file is too).
cmp -s "$F" <("$T" --completion bash) || fail "$F differs from terrastat --completion bash"
"$T" --completion zsh >/dev/null 2>&1 && fail "--completion zsh accepted"

# shellcheck source=/dev/null
source "$F"
# complete WORDS...: the candidates for the last word (COMPREPLY), one a line.
complete_words() {
  COMP_WORDS=("$@")
  COMP_CWORD=$(($# - 1))
  COMPREPLY=()
  _terrastat
  printf '%s\n' "${COMPREPLY[@]}"
}

commands=$("$T" --help | awk '/^commands:/ {on = 1; next} on && NF {print $1}')
[ -n "$commands" ] || fail "no commands in terrastat --help"
top=$(complete_words terrastat "")
for c in $commands; do
  grep -qx -- "$c" <<<"$top" || fail "command $c not completed"
done
checked=0
for c in $commands; do
  offered=$(complete_words terrastat "$c" --)
  # Every --option the command's help names (its usage lines and option list).
  for o in $("$T" "$c" --help | grep -o -- '--[a-z][a-z0-9-]*' | sort -u); do
    grep -qx -- "$o" <<<"$offered" || fail "$c: $o (in its --help) not completed"
    checked=$((checked + 1))
  done
  for o in --help --json --quiet; do
    grep -qx -- "$o" <<<"$offered" || fail "$c: $o not completed"
  done
done
[ "$checked" -ge 50 ] || fail "only $checked options checked: help texts not read?"

# Negative controls: another command's option is not offered; a prefix narrows; a valued
# option is followed by file names, not options.
complete_words terrastat render -- | grep -qx -- "--csv" && fail "render offered decode's --csv"
[ "$(complete_words terrastat render --re)" = "--region" ] || fail "--re did not narrow to --region"
dir=$(mktemp -d)
touch "$dir/map.tstat"
got=$(complete_words terrastat render --out "$dir/m")
[ "$got" = "$dir/map.tstat" ] || fail "after --out: '$got', expected the file"
rm -rf "$dir"
complete_words terrastat frobnicate -- | grep -q . && fail "an unknown command got options"

if [ "$fails" -ne 0 ]; then
  echo "$fails failure(s)"
  exit 1
fi
echo "ok: $(wc -w <<<"$commands") commands, $checked options completed"
