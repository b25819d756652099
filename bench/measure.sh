# measure NAME COMMAND...: for the bench/compare_*.sh scripts (sourced; DIR
# and REPEAT set by the caller). COMMAND runs once unmeasured (a warm-up),
# then REPEAT times under /usr/bin/time -v; the fastest run by wall time is
# kept for every command alike (the machine is shared): its stdout in
# $DIR/NAME.json, its time report in $DIR/NAME.time. Prints the walls, the
# best and the peak RSS in MiB.
measure() {
  name=$1; shift
  best=
  walls=
  "$@" > /dev/null 2>&1  # warm-up, not measured
  for i in $(seq "$REPEAT"); do
    /usr/bin/time -v "$@" > "$DIR/$name.run.json" 2> "$DIR/$name.run.time"
    w=$(grep 'Elapsed (wall clock)' "$DIR/$name.run.time" | awk '{n=split($NF,a,":"); s=0; for(k=1;k<=n;k++) s=s*60+a[k]; print s}')
    walls="$walls $w"
    if [ -z "$best" ] || awk "BEGIN{exit !($w < $best)}"; then
      best=$w
      mv "$DIR/$name.run.json" "$DIR/$name.json"
      mv "$DIR/$name.run.time" "$DIR/$name.time"
    fi
  done
  rm -f "$DIR/$name.run.json" "$DIR/$name.run.time"
  rss=$(grep 'Maximum resident' "$DIR/$name.time" | awk '{printf "%.0f", $NF/1024}')
  echo "$name walls:$walls s -> best $best s, rss_mib=$rss"
}
