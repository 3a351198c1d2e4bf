#!/usr/bin/env bash
# The firmware, run: cross-builds the Cortex-M4F images (cmake/arm-none-eabi.cmake)
# with compiled-in recordings, runs them under QEMU (mps2-an386, semihosting)
# and compares their events with their host twins' (the same replay.c and
# recording through the same C API and configuration, built for the host) —
# the same events in the same order, same counts, times within one sample
# period — and each host twin's with `kinema events` on the recording's log.
# Two configurations:
#   full       every detector, on the host build's 20 s pocket walk (with gyro)
#   pedometer  steps only, no attitude filter, 8-event queue, on the same walk
#              with the accelerometer alone: it must count the walk's steps
# Also checks that no image links an allocator or exception support, and the
# sizes (full: the issue's goals; pedometer: the goals and a floor just past
# what was reached). Prints the size table and the cost lines.
#
#   firmware_qemu_test.sh SOURCE_DIR HOST_BUILD_DIR [ARM_BUILD_DIR]
#
# Build trees: ARM_BUILD_DIR (full), ARM_BUILD_DIR-pedometer, and
# ARM_BUILD_DIR-pedometer-host (the pedometer's host twin: native, KINEMA_HOST=OFF).
#
# Exit 0 pass, 1 fail, 77 skipped (no cross compiler or no qemu-system-arm).
set -euo pipefail

src=$(cd "$1" && pwd)
host=$(cd "$2" && pwd)
arm=${3:-$host/firmware-arm}
pedometer=${arm}-pedometer
pedometer_host=${arm}-pedometer-host
qemu_timeout_s=120
# The issue's goals, bytes: full pipeline without model < 64 KiB flash and
# < 16 KiB RAM (static; the stack is reported on its own).
full_flash_limit=$((64 * 1024))
full_ram_limit=$((16 * 1024))
# Pedometer only: goals < 16 KiB flash, < 2 KiB RAM; reached 11,336 / 1,648
# since review9's settings checks (a rate, a reference pressure, a height that
# is no value fall back to the defaults; a sample's own gyroscope only),
# 11,216 / 1,648 since session 8's pipeline_fuzz fixes (the time range, saturated gaps, the
# latest emission's time for a queue overflow), 11,168 / 1,616 since the
# steps17 round's point-sample rules (10,736 / 1,600 before;
# README, "Firmware"; 10,560 / 1,576 before the steps13 round's sampling-rate
# mends and the steps14 round's wrist-lever settings, 10,448 / 1,560 before
# the steps11 round's accelerometer-only tilt check): the floors sit just past that.
ped_flash_limit=11400
ped_ram_limit=1664
# The pedometer must count the walk: within this share of the log's true_steps.
ped_step_tolerance=0.2
pedometer_options=(-DKINEMA_WITH_GESTURES=OFF -DKINEMA_WITH_VERTICAL=OFF -DKINEMA_WITH_ACTIVITY=OFF
  -DKINEMA_WITH_MAG=OFF -DKINEMA_WITH_BARO=OFF -DKINEMA_WITH_ATTITUDE=OFF -DKINEMA_EVENT_QUEUE_CAPACITY=8)
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

for tool in arm-none-eabi-gcc arm-none-eabi-g++ arm-none-eabi-size arm-none-eabi-nm qemu-system-arm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: $tool not installed (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm)"
    exit 77
  fi
done

fail() { echo "FAIL: $*"; exit 1; }

recording_c=$host/apps/firmware/recording_walk_pocket.c
recording_log=$host/apps/firmware/walk_pocket_20s.csv
host_twin=$host/apps/firmware/kinema_fw_host
gen_recording=$host/apps/firmware/kinema_gen_recording
kinema=$host/apps/kinema
for f in "$recording_c" "$recording_log" "$host_twin" "$gen_recording" "$kinema"; do
  [[ -e $f ]] || fail "$f missing: build the host tree first"
done

configure_and_build() {  # DIR TARGET [cmake options...]: a cross build
  local dir=$1 target=$2
  shift 2
  build_tree "$dir" "$target" -DCMAKE_TOOLCHAIN_FILE="$src/cmake/arm-none-eabi.cmake" \
    -DCMAKE_BUILD_TYPE=MinSizeRel "$@"
}
build_tree() {  # DIR TARGET [cmake options...]
  local dir=$1 target=$2
  shift 2
  mkdir -p "$dir"
  cmake -S "$src" -B "$dir" -G Ninja -DKINEMA_HOST=OFF "${launcher[@]}" "$@" >"$dir/kinema-configure.log" 2>&1 ||
    { cat "$dir/kinema-configure.log"; fail "configure $dir"; }
  cmake --build "$dir" --target "$target" >"$dir/kinema-build.log" 2>&1 ||
    { cat "$dir/kinema-build.log"; fail "build $target in $dir"; }
  if grep -q "warning:" "$dir/kinema-build.log"; then
    grep -B2 -A4 "warning:" "$dir/kinema-build.log"
    fail "warnings in the build ($dir)"
  fi
}

mkdir -p "$(dirname "$arm")"
echo "== cross build (full configuration): $arm"
configure_and_build "$arm" all -DKINEMA_FW_LTO=OFF -DKINEMA_FW_RECORDING="$recording_c"

# The pedometer's recording: the same walk with the accelerometer alone (the
# gyroscope, magnetometer and barometer columns dropped), as an
# accelerometer-only product sees it. Rewritten only when it changes, so that
# the trees rebuild only then.
ped_log=$pedometer/walk_pocket_accel_20s.csv
ped_recording_c=$pedometer/recording_walk_pocket_accel.c
mkdir -p "$pedometer"
awk -F, 'BEGIN { OFS = "," }
  /^#/ { print; next }
  !header { header = 1; for (i = 1; i <= NF; ++i) drop[i] = $i ~ /^(gx|gy|gz|mx|my|mz|p)$/ }
  { line = ""; n = 0
    for (i = 1; i <= NF; ++i) if (!drop[i]) line = n++ ? line "," $i : $i
    print line }' "$recording_log" >"$ped_log.new"
if ! cmp -s "$ped_log.new" "$ped_log"; then mv "$ped_log.new" "$ped_log"; else rm "$ped_log.new"; fi
"$gen_recording" "$ped_log" walk_pocket_accel "$ped_recording_c.new" 2>/dev/null || fail "kinema_gen_recording $ped_log"
if ! cmp -s "$ped_recording_c.new" "$ped_recording_c"; then mv "$ped_recording_c.new" "$ped_recording_c"; else rm "$ped_recording_c.new"; fi

echo "== cross build (pedometer only): $pedometer"
# Link-time optimisation: about 1 KB less flash on the pedometer (and faster).
configure_and_build "$pedometer" all "${pedometer_options[@]}" -DKINEMA_FW_LTO=ON \
  -DKINEMA_FW_RECORDING="$ped_recording_c"
echo "== host twin (pedometer only): $pedometer_host"
build_tree "$pedometer_host" kinema_fw_host -DCMAKE_BUILD_TYPE=Release "${pedometer_options[@]}" \
  -DKINEMA_FW_RECORDING="$ped_recording_c"

image=$arm/apps/firmware/kinema_fw.elf
ped_image=$pedometer/apps/firmware/kinema_fw.elf
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run_qemu() {  # IMAGE OUT
  echo "== QEMU: $1"
  local status
  set +e
  # Semihosting output into a file of its own (without a chardev QEMU picks
  # stdout or stderr depending on what else owns stdio); -icount shift=0: one
  # instruction per virtual nanosecond, so SysTick counts instructions.
  timeout "$qemu_timeout_s" qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
    -chardev file,id=semihosting,path="$2" \
    -semihosting-config enable=on,target=native,chardev=semihosting \
    -icount shift=0 -kernel "$1" >"$work/qemu.out" 2>&1
  status=$?
  set -e
  [[ $status -eq 0 ]] || { cat "$2" "$work/qemu.out"; fail "QEMU exit status $status (124 = timeout)"; }
  grep -qx DONE "$2" || { cat "$2"; fail "the image did not finish"; }
}
run_qemu "$image" "$work/arm.txt"
run_qemu "$ped_image" "$work/ped_arm.txt"
"$host_twin" >"$work/host.txt" || fail "host twin failed"
"$pedometer_host/apps/firmware/kinema_fw_host" >"$work/ped_host.txt" || fail "pedometer host twin failed"

# Same events: class and integer fields; *_us times within one sample period;
# scaled measurements (cadence, altitude, ...) within 2 % or 2 units.
compare() {  # A B LABEL
  awk -v label="$3" '
    function fields(line, arr,   n, i, kv, parts) {
      delete arr
      n = split(line, parts, " ")
      arr["_class"] = parts[2]
      for (i = 3; i <= n; ++i) { split(parts[i], kv, "="); arr[kv[1]] = kv[2] }
    }
    function abs(x) { return x < 0 ? -x : x }
    FNR == NR {
      if ($1 == "RECORDING") { for (i = 2; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == "period_us") period = kv[2] } }
      if ($1 == "EV") a[++na] = $0
      if ($1 == "END") enda = $0
      next
    }
    $1 == "EV" { b[++nb] = $0 }
    $1 == "END" { endb = $0 }
    END {
      if (period <= 0) { print label ": no sample period"; exit 1 }
      exact["sensor"] = exact["code"] = exact["count"] = exact["kind"] = exact["direction"] = 1
      exact["state"] = exact["via"] = exact["delta"] = exact["label"] = 1
      bad = 0
      if (na != nb) { printf "%s: %d events against %d\n", label, na, nb; bad = 1 }
      n = na < nb ? na : nb
      worst_dt = 0
      for (i = 1; i <= n; ++i) {
        fields(a[i], fa); fields(b[i], fb)
        if (fa["_class"] != fb["_class"]) { printf "%s: event %d is %s against %s\n", label, i, fa["_class"], fb["_class"]; bad = 1; break }
        for (k in fa) {
          if (k == "_class") continue
          if (!(k in fb)) { printf "%s: event %d lacks %s\n", label, i, k; bad = 1; continue }
          d = abs(fa[k] - fb[k])
          if (k ~ /_us$/) { if (d > worst_dt) worst_dt = d; ok = d <= period }
          else if (k in exact) ok = d == 0
          else ok = d <= 2 || d <= 0.02 * abs(fa[k])
          if (!ok) { printf "%s: event %d (%s) %s=%s against %s\n", label, i, fa["_class"], k, fa[k], fb[k]; bad = 1 }
        }
      }
      fields(enda, ea); fields(endb, eb)
      split("imu_samples baro_samples rejected gaps steps events", keys, " ")
      for (j in keys) if (ea[keys[j]] != eb[keys[j]]) { printf "%s: END %s=%s against %s\n", label, keys[j], ea[keys[j]], eb[keys[j]]; bad = 1 }
      if (bad) exit 1
      printf "%s: %d events, same classes, counts and payloads; largest time difference %d us (limit %d)\n", label, na, worst_dt, period
    }' "$1" "$2"
}

compare "$work/arm.txt" "$work/host.txt" "firmware vs host twin" || { diff "$work/arm.txt" "$work/host.txt" | head -40; fail "firmware and host differ"; }
compare "$work/ped_arm.txt" "$work/ped_host.txt" "pedometer firmware vs host twin" ||
  { diff "$work/ped_arm.txt" "$work/ped_host.txt" | head -40; fail "pedometer firmware and host differ"; }

# A host twin against the CLI on the log its recording came from (checks that
# the recording and the C API carry what `kinema events` sees). CLASSES: the
# event classes the twin's configuration can emit (the CLI runs everything).
cli_compare() {  # TWIN_OUTPUT LOG CLASSES LABEL
  local period_line
  period_line=$(grep -m1 '^RECORDING' "$1" | grep -o 'period_us=[0-9]*')
  "$kinema" events "$2" | awk -v p="$period_line" -v keep="^($3)$" '
    function num(key,   r) { if (match($0, "\"" key "\":-?[0-9.]+")) { r = substr($0, RSTART + length(key) + 3, RLENGTH - length(key) - 3); return sprintf("%.0f", r * 1e6) } return "" }
    /"class":"(VERSION|END)"/ { next }
    { match($0, /"class":"[A-Z]+"/); cls = substr($0, RSTART + 9, RLENGTH - 10)
      if (cls !~ keep) next
      line = "EV " cls " t_us=" num("t") " t_emit_us=" num("t_emit")
      if (match($0, /"count":[0-9]+/) && cls == "STEP") line = line " " substr($0, RSTART + 1, 5) "=" substr($0, RSTART + 8, RLENGTH - 8)
      print line }
    BEGIN { print "RECORDING " p }' >"$work/cli.txt"
  # Keep what the JSON and the text share: class, times, and a step's count.
  awk -v p="$period_line" '$1 == "RECORDING" { print "RECORDING " p }
       $1 == "EV" { line = $1 " " $2 " " $3 " " $4; if ($2 == "STEP") line = line " " $5; print line }' \
    "$1" >"$work/twin_short.txt"
  compare "$work/twin_short.txt" "$work/cli.txt" "$4" || fail "$4: they differ"
}
cli_compare "$work/host.txt" "$recording_log" "[A-Z]+" "host twin vs kinema events"
# The pedometer build has the step detector and the pipeline's checks, no
# attitude filter (so no REST / MOTION) and no other detector.
cli_compare "$work/ped_host.txt" "$ped_log" "STEP|GAP|ERROR" "pedometer host twin vs kinema events"

# The pedometer counts the walk: STEP events, and a total near the truth.
true_steps=$(awk -F': *' '$1 == "# true_steps" { print $2; exit }' "$ped_log")
[[ -n $true_steps && $true_steps -gt 0 ]] || fail "$ped_log has no true_steps"
ped_steps=$(awk '$1 == "END" { for (i = 2; i <= NF; ++i) { split($i, kv, "="); if (kv[1] == "steps") print kv[2] } }' "$work/ped_arm.txt")
ped_step_events=$(grep -c '^EV STEP ' "$work/ped_arm.txt" || true)
echo "pedometer firmware: $ped_steps steps ($ped_step_events STEP events) of $true_steps true steps"
(( ped_step_events > 0 )) || fail "the pedometer firmware emitted no STEP event"
awk -v n="$ped_steps" -v t="$true_steps" -v tol="$ped_step_tolerance" 'BEGIN { d = n - t; if (d < 0) d = -d; exit !(d <= tol * t) }' ||
  fail "the pedometer firmware counted $ped_steps steps, the walk has $true_steps"

# No allocator, no exception machinery in either image.
for elf in "$image" "$arm/apps/firmware/kinema_fw_size.elf" "$ped_image" "$pedometer/apps/firmware/kinema_fw_size.elf"; do
  if arm-none-eabi-nm "$elf" | grep -E ' (malloc|_malloc_r|calloc|realloc|free|_free_r|_sbrk|_sbrk_r|_Znwj|_Znaj|__cxa_throw|__cxa_allocate_exception|__gxx_personality_v0)$'; then
    fail "$elf links an allocator or exception support"
  fi
done

# Sizes of the size probe (engine + C API + start-up, no recording, no I/O):
# flash = code + constants + initialised data; RAM = data + bss (the engine's
# storage included); the stack is measured by painting it in the QEMU run.
section() { arm-none-eabi-size -A "$1" | awk -v s="$2" '$1 == s { print $2 } END {}' | head -1; }
sizes() {  # ELF -> "flash ram"
  local t=0 s v
  for s in .isr_vector .text .ARM.exidx .init_array .data; do v=$(section "$1" "$s"); t=$((t + ${v:-0})); done
  local d b
  d=$(section "$1" .data); b=$(section "$1" .bss)
  echo "$t $(( ${d:-0} + ${b:-0} ))"
}
read -r full_flash full_ram < <(sizes "$arm/apps/firmware/kinema_fw_size.elf")
read -r ped_flash ped_ram < <(sizes "$pedometer/apps/firmware/kinema_fw_size.elf")
echo
echo "| configuration | flash (bytes) | RAM (bytes) |"
echo "|---|---|---|"
echo "| full pipeline | $full_flash | $full_ram |"
echo "| pedometer only | $ped_flash | $ped_ram |"
echo "full: $(grep '^COST' "$work/arm.txt")"
echo "full: $(grep '^CALIB' "$work/arm.txt")"
echo "pedometer: $(grep '^COST' "$work/ped_arm.txt")"
echo "pedometer: $(grep '^CALIB' "$work/ped_arm.txt")"
(( full_flash < full_flash_limit )) || fail "full pipeline flash $full_flash >= $full_flash_limit"
(( full_ram < full_ram_limit )) || fail "full pipeline RAM $full_ram >= $full_ram_limit"
(( ped_flash < ped_flash_limit )) || fail "pedometer flash $ped_flash >= $ped_flash_limit"
(( ped_ram < ped_ram_limit )) || fail "pedometer RAM $ped_ram >= $ped_ram_limit"
echo "PASS"
