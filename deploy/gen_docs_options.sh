#!/usr/bin/env bash
# Regenerates the option tables in docs/*.md from the programs: every block between
#   <!-- generated: PROGRAM [SUBCOMMAND...] --help-markdown -->
# and
#   <!-- end generated -->
# (outside fenced code) is replaced by what BIN_DIR/PROGRAM [SUBCOMMAND...] --help-markdown
# prints (the option table each program declares, as a Markdown table). The programs run with an empty
# environment and HOME='~', so machine-dependent defaults ($LCM_DEFAULT_URL, the XDG data
# directory) print the same everywhere.
# Usage: deploy/gen_docs_options.sh [--check] [BIN_DIR]   (BIN_DIR: build/bin)
# --check changes nothing: it prints the difference and exits 1 when a page is not what the
# programs print (the ctest docs_option_tables_match_programs).
set -euo pipefail
check=0
if [[ ${1:-} == --check ]]; then check=1; shift; fi
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$(cd "${1:-$root/build/bin}" && pwd)

begin='^<!-- generated: (.+) --help-markdown -->$'
end='<!-- end generated -->'

# render FILE: FILE with every generated block filled in from the programs, on stdout.
render() {
  local file=$1 line inside=0 fenced=0 words
  while IFS= read -r line || [[ -n $line ]]; do
    # A marker inside a fenced code block is an example, not a block to fill.
    if ((!inside)) && [[ $line =~ ^[[:space:]]*'```' ]]; then fenced=$((1 - fenced)); fi
    if ((!fenced)) && [[ $line =~ $begin ]]; then
      ((inside)) && { echo "$file: '$line' inside another generated block" >&2; return 1; }
      printf '%s\n' "$line"
      read -ra words <<< "${BASH_REMATCH[1]}"
      if ! env -i HOME='~' "$bin/${words[0]}" "${words[@]:1}" --help-markdown; then
        echo "$file: '${BASH_REMATCH[1]} --help-markdown' failed" >&2
        return 1
      fi
      inside=1
      blocks=$((blocks + 1))
      continue
    fi
    if ((!fenced)) && [[ $line == "$end" ]]; then
      ((inside)) || { echo "$file: '$end' without a generated block" >&2; return 1; }
      inside=0
    fi
    ((inside)) || printf '%s\n' "$line"
  done < "$file"
  ((inside)) && { echo "$file: generated block not closed by '$end'" >&2; return 1; }
  return 0
}

status=0 blocks=0
for file in "$root"/docs/*.md; do
  grep -Eq "$begin" "$file" || continue
  rendered=$(mktemp)
  render "$file" > "$rendered" || { rm -f "$rendered"; exit 2; }
  if ((check)); then
    if ! diff -u --label "$file (in the tree)" --label "$file (as the programs print it)" \
        "$file" "$rendered"; then
      echo "${file#"$root"/}: an option table differs from its program;" \
           "run deploy/gen_docs_options.sh to regenerate it" >&2
      status=1
    fi
    rm -f "$rendered"
  elif cmp -s "$file" "$rendered"; then
    rm -f "$rendered"
  else
    cat "$rendered" > "$file"
    rm -f "$rendered"
    echo "regenerated ${file#"$root"/}"
  fi
done
((blocks > 0)) || { echo "no generated option tables in $root/docs" >&2; exit 2; }
((check)) && ((status == 0)) && echo "gen_docs_options: $blocks option tables match the programs"
exit $status
