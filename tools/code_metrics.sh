#!/usr/bin/env bash
# The numbers docs/architecture.md ("Measuring the code") keeps: the longest
# functions, the largest source files, history in names and comments,
# scratch-file sites, how many times each concept is declared, error
# messages not built with fmt, and rate units compared as text.
#
# Needs bash, GNU grep/awk/sort and universal-ctags (Debian package
# universal-ctags: `apt-get install universal-ctags`), for the functions'
# first and last lines (its `end:` field). Run from anywhere:
#   tools/code_metrics.sh            # everything
#   tools/code_metrics.sh functions  # one part: functions, files, history, scratch, concepts,
#                                    # messages, units
set -euo pipefail
cd "$(dirname "$0")/.."

# The code that counts: the library, the command and the Python bindings.
CODE=(src apps python/src)
TOP=${TOP:-10}

functions() {
  command -v ctags >/dev/null || { echo "code_metrics: needs universal-ctags (apt-get install universal-ctags)" >&2; exit 2; }
  echo "== longest functions (lines, first to last; top $TOP) in ${CODE[*]}"
  # Functions (kind f) with their line and end fields; lambdas count with
  # the function that holds them.
  ctags -R --languages=C++ --kinds-C++=f --fields=+ne --extras=-F -o - "${CODE[@]}" |
    awk -F'\t' '{
      line = ""; end = "";
      for (i = 4; i <= NF; i++) {
        if ($i ~ /^line:/) line = substr($i, 6);
        if ($i ~ /^end:/) end = substr($i, 5);
      }
      if (line != "" && end != "") printf "%6d  %s:%s  %s\n", end - line + 1, $2, line, $1;
    }' | sort -rn | head -n "$TOP"
  echo "functions over 120 lines: $(ctags -R --languages=C++ --kinds-C++=f --fields=+ne --extras=-F -o - "${CODE[@]}" |
    awk -F'\t' '{ l = e = 0; for (i = 4; i <= NF; i++) { if ($i ~ /^line:/) l = substr($i, 6); if ($i ~ /^end:/) e = substr($i, 5) }
                  if (e - l + 1 > 120) n++ } END { print n + 0 }')"
}

files() {
  echo "== largest source files (lines; top $TOP) in ${CODE[*]} include"
  find "${CODE[@]}" include -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -print0 |
    xargs -0 wc -l | grep -v ' total$' | sort -rn | head -n "$TOP"
  echo "files over 700 lines: $(find "${CODE[@]}" include -type f \( -name '*.cpp' -o -name '*.hpp' \) -print0 |
    xargs -0 wc -l | grep -v ' total$' | awk '$1 > 700' | wc -l)"
}

# History as names and comments: issue and round numbers, the design notes'
# section numbers and the notes file that are not in the repository.
HISTORY='\bissue[ -]?[0-9]+|\bround[ -][0-9]|Issue-|design §|notes/model_v2'
HISTORY_PATHS=(src include apps python tests fuzz bench tools CMakeLists.txt Makefile)

history() {
  echo "== history mentions (grep -rniE '$HISTORY')"
  # This script holds the pattern itself: left out.
  grep -rniE "$HISTORY" "${HISTORY_PATHS[@]}" --exclude=code_metrics.sh --exclude='*.pyc' || true
  echo "history mentions: $(grep -rniE "$HISTORY" "${HISTORY_PATHS[@]}" --exclude=code_metrics.sh --exclude='*.pyc' | wc -l)"
  echo "file names: $(find "${HISTORY_PATHS[@]}" -type f | grep -ciE 'issue[0-9]|_rest_|model_v2|round[0-9]' || true)"
}

# Where a temporary or scratch file is made in the library or bindings
# (a pipeline that needs a file where it could take data).
SCRATCH='temp_directory_path|mkstemp|mkdtemp|tmpnam|tmpfile\(|[Ss]cratch (file|folder|CSV|dir)'

scratch() {
  echo "== scratch-file sites (grep -rnE '$SCRATCH' src python/src)"
  grep -rnE "$SCRATCH" src python/src || true
  echo "scratch-file sites: $(grep -rnE "$SCRATCH" src python/src | wc -l)"
}

# How many times a concept is declared: the enums, binomial(), and the
# tables that spell out every Allan-family statistic.
STATS='adev|oadev|mdev|tdev|hdev|ohdev|totdev|mtotdev|ttotdev|htotdev|theo1|pdev|mtie|tierms|gradev'
concepts() {
  local where=(src include apps python/src python/resotherm)
  echo "== declarations per concept in ${where[*]}"
  for e in ThermometerKind Statistic RateUnit; do
    printf '%-28s %s\n' "enum class $e" "$(grep -rnE "enum class $e\b" "${where[@]}" | wc -l)  $(grep -rlE "enum class $e\b" "${where[@]}" | tr '\n' ' ')"
  done
  # A definition: a return type before the name and a body after the list.
  printf '%-28s %s\n' "binomial() definitions" \
    "$(grep -rnE '^[A-Za-z_:<> ]*[A-Za-z_>] +binomial\([^;]*\)[^;]*\{' "${where[@]}" | wc -l)  $(grep -rlE '^[A-Za-z_:<> ]*[A-Za-z_>] +binomial\([^;]*\)[^;]*\{' "${where[@]}" | tr '\n' ' ')"
  # Statistic tables: a brace list naming 10 or more statistics
  # (Statistic::x or "x"), a switch giving 10 or more of them a name, or a
  # loop that walks the enum by static_cast.
  local tables=0 f n sites=""
  set +o pipefail  # a file without a match counts 0
  while IFS= read -r f; do
    n=$(tr '\n' ' ' <"$f" | grep -oE '[[{][^][{}]*[]}]' |
      awk -v s="$STATS" '/case / { next } { c = 0; delete seen; t = $0
        while (match(t, "(Statistic::|\")(" s ")([^a-z0-9_]|$)")) { w = substr(t, RSTART, RLENGTH); sub(/^(Statistic::|")/, "", w); sub(/[^a-z0-9_]$/, "", w); if (!(w in seen)) { seen[w]; c++ } t = substr(t, RSTART + RLENGTH) }
        if (c >= 10) n++ } END { print n + 0 }')
    n=$((n + $(grep -cE "case ([a-z]+::)?Statistic::($STATS): return \"" "$f" | awk '{ print ($1 >= 10) }')))
    n=$((n + $(grep -cE 'static_cast<([a-z]+::)?Statistic>\(' "$f" || true)))
    if [ "$n" -gt 0 ]; then tables=$((tables + n)); sites="$sites $f($n)"; fi
  done < <(grep -rlE "Statistic::|\"(oadev|ohdev|mtotdev)\"" "${where[@]}")
  set -o pipefail
  printf '%-28s %s\n' "statistic tables" "$tables $sites"
}

# Error messages built otherwise than with fmt: a throw whose line joins
# text with + (outside an fmt:: call), or calls std::to_string or snprintf.
messages() {
  echo "== thrown messages not built with fmt (throw lines with + and no fmt::, or to_string/snprintf) in ${CODE[*]}"
  local plus other
  plus=$(grep -rnE 'throw ' "${CODE[@]}" | grep '+' | grep -v 'fmt::' || true)
  other=$(grep -rnE 'throw .*(to_string|snprintf)' "${CODE[@]}" || true)
  [ -z "$plus$other" ] || printf '%s\n' "$plus" "$other" | grep -v '^$'
  echo "messages joined with +: $(printf '%s' "$plus" | grep -c . || true)"
  echo "messages with to_string or snprintf: $(printf '%s' "$other" | grep -c . || true)"
}

# A rate unit tested by its text instead of core::RateUnit.
UNIT_TEXT='[!=]= *"(°/h|°/s|m°/s|rad/s|deg/h|deg/s|dph|dps|mdps|radps|rads)"'

units() {
  echo "== rate units compared as text (grep -rnE '$UNIT_TEXT') in ${CODE[*]}"
  grep -rnE "$UNIT_TEXT" "${CODE[@]}" || true
  echo "rate units compared as text: $(grep -rnE "$UNIT_TEXT" "${CODE[@]}" | wc -l)"
}

parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(functions files history scratch concepts messages units)
for p in "${parts[@]}"; do
  case "$p" in
    functions | files | history | scratch | concepts | messages | units) "$p"; echo ;;
    *) echo "code_metrics: unknown part '$p' (functions, files, history, scratch, concepts, messages, units)" >&2; exit 2 ;;
  esac
done
