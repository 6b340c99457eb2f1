#!/usr/bin/env bash
# Fails when the documentation names something that does not exist. Run after the release
# build (tools/scripts/test.sh does); BUILD defaults to build/release.
#  1. Commands: every `terrastat NAME` in README.md and docs/*.md (shell blocks and inline
#     code) must be a command of the built CLI (`terrastat NAME --help` exits 0), and
#     every --option written after it on that line must appear in that --help text. The
#     same for `terrastatd ...` lines against `terrastatd --help`. Help texts are read from
#     the binaries at run time, so commands other areas add are checked as they land.
#  2. Binaries: every `bench_*` and `terrastatd` named in inline code exists in BUILD.
#  3. Paths: every repository path in inline code in README.md and docs/architecture.md
#     exists (generated outputs out/…, OUT/…, DIR/…, build/… and ../shared/… excepted), and
#     every relative Markdown link or image in README.md and docs/*.md resolves.
#  4. No merge-conflict marker left in any tracked text file (a conflict block committed
#     into docs/paper-departures.md once went unnoticed: it renders as plain text).
# Prints one line per problem and exits 1 if there was any.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
build=${1:-build/release}
cli="$build/tools/terrastat/terrastat"
[ -x "$cli" ] || { echo "docs: no $cli (build the release preset first)" >&2; exit 2; }
docs=(README.md docs/*.md)
problems=0
problem() { echo "docs: $*" >&2; problems=$((problems + 1)); }

# Code in a Markdown file, one snippet a line as FILE:LINE:TEXT: each line of a shell block
# (```sh, bash, shell or console; a comment after " #" dropped) and each inline code span
# outside fenced blocks. Other fenced blocks are diagrams and tables, not commands.
code_snippets() {
  awk -v f="$1" '
    /^[[:space:]]*```/ {
      if (fenced) { fenced = 0; shell = 0 } else { fenced = 1; shell = ($0 ~ /```(sh|bash|shell|console)[[:space:]]*$/) }
      next
    }
    fenced && shell { sub(/[[:space:]]#.*/, ""); print f ":" NR ":" $0; next }
    fenced { next }
    {
      line = $0
      while (match(line, /`[^`]+`/)) {
        print f ":" NR ":" substr(line, RSTART + 1, RLENGTH - 2)
        line = substr(line, RSTART + RLENGTH)
      }
    }' "$1"
}

declare -A help_text help_ok
# --help of a command ("terrastat NAME" or "terrastatd"), cached; false when it does not run.
load_help() {
  local key=$1 out rc=0
  [ -n "${help_ok[$key]+x}" ] && { [ "${help_ok[$key]}" = 1 ]; return; }
  case $key in
    terrastatd)
      local bin
      bin=$(find "$build" -type f -name terrastatd -perm -u+x 2>/dev/null | head -n1)
      if [ -z "$bin" ]; then out=""; rc=127; else out=$("$bin" --help 2>&1) || rc=$?; fi ;;
    *) out=$("$cli" "${key#terrastat }" --help 2>&1) || rc=$? ;;
  esac
  help_text[$key]=$out
  if [ "$rc" -eq 0 ]; then help_ok[$key]=1; else help_ok[$key]=0; fi
  [ "$rc" -eq 0 ]
}

# 1. Commands and their options.
for f in "${docs[@]}"; do
  while IFS= read -r snippet; do
    where=${snippet%%:*}; rest=${snippet#*:}; where="$where:${rest%%:*}"; text=${rest#*:}
    # Each `terrastat NAME …` or `terrastatd …` in the snippet, up to the next one.
    while [[ $text =~ (^|[^A-Za-z0-9_./-])(terrastatd|terrastat[[:space:]]+([a-z][a-z0-9_-]*))([^A-Za-z0-9_.-]|$) ]]; do
      if [ "${BASH_REMATCH[2]}" = terrastatd ]; then key=terrastatd; else key="terrastat ${BASH_REMATCH[3]}"; fi
      text=${text#*"${BASH_REMATCH[2]}"}
      tail=${text%%terrastat*}
      if ! load_help "$key"; then
        problem "$where: \`$key\` is not a command of the build (\`$key --help\` fails)"
        continue
      fi
      for opt in $(grep -oE -- '--[a-z][a-z0-9-]*' <<<"$tail" | sort -u); do
        grep -qE -- "(^|[^a-z0-9-])$opt([^a-z0-9-]|$)" <<<"${help_text[$key]}" ||
          problem "$where: \`$key\` documents $opt, which its --help does not mention"
      done
    done
  done < <(code_snippets "$f")
done

# 2. Binaries named in inline code.
for name in $(cat "${docs[@]}" | grep -oE '`(bench_[a-z0-9_]+|terrastatd)`' | tr -d '`' | sort -u); do
  [ -n "$(find "$build" -type f -name "$name" -perm -u+x 2>/dev/null | head -n1)" ] ||
    problem "a binary \`$name\` is named in the docs but not built in $build"
done

# 3a. Paths in README.md and docs/architecture.md. A path is a word of code (inline or a
# shell block) made of path characters that contains a / or ends in an extension this
# repository uses. Globbing is off while words are split.
set -f
mapfile -t tracked < <(git ls-files)
exists() {  # $1: one path (no braces); true if it names a tracked file or a folder of one
  local p=${1%/} t
  [ -e "$p" ] && return 0
  if [[ $p != */* ]]; then  # a bare file name: anywhere in the tree
    for t in "${tracked[@]}"; do [ "${t##*/}" = "$p" ] && return 0; done
  fi
  return 1
}
for f in README.md docs/architecture.md; do
  while IFS= read -r snippet; do
    where=${snippet%%:*}; rest=${snippet#*:}; where="$where:${rest%%:*}"
    read -ra words <<<"${rest#*:}"
    for tok in "${words[@]}"; do
      tok=${tok%[,.;:]}
      [[ $tok =~ ^[A-Za-z0-9_.+-][A-Za-z0-9_.+{},*/-]*$ ]] || continue
      [[ $tok == */* || $tok =~ \.(md|sh|toml|cmake|cpp|hpp|png|json|txt|supp)$ ]] || continue
      [[ $tok =~ ^[0-9] ]] && continue  # a quantity such as 1/S_w, not a path
      case $tok in out/* | OUT/* | DIR/* | build/* | ../shared*) continue ;; esac
      missing=""
      # Brace lists expand to every member (path characters only: safe to eval).
      for p in $(eval "echo $tok"); do
        if [[ $p == *"*"* ]]; then
          set +f
          compgen -G "$p" >/dev/null || missing=$p
          set -f
        elif ! exists "$p" && { [ "$f" = README.md ] || ! exists "docs/$p"; }; then
          missing=$p
        fi
      done
      [ -z "$missing" ] || problem "$where: \`$tok\` names $missing, which does not exist"
    done
  done < <(code_snippets "$f")
done
set +f

# 3b. Relative Markdown links and images, from the linking file's folder.
for f in "${docs[@]}"; do
  dir=$(dirname "$f")
  while IFS=: read -r line target; do
    target=${target#*](}; target=${target%)}; target=${target%%#*}
    [ -z "$target" ] && continue
    case $target in http://* | https://* | mailto:*) continue ;; esac
    [ -e "$dir/$target" ] || problem "$f:$line: link to $target, which does not exist"
  done < <(grep -noE '\]\([^) ]+\)' "$f")
done

# 4. Conflict markers: a line that is exactly a marker (<<<<<<< x, =======, >>>>>>> x) in a
# tracked, non-binary file. Only the 7-character forms git writes, at the start of a line.
while IFS= read -r hit; do
  problem "$hit: merge-conflict marker"
done < <(git grep -nIE '^(<{7} |>{7} |={7}$)' -- . ':!*.pcap' || true)

if [ "$problems" -gt 0 ]; then
  echo "docs: $problems problems above" >&2
  exit 1
fi
echo "docs: commands, options, binaries and paths in README.md and docs/ all exist"
