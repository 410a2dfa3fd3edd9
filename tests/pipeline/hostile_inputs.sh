#!/usr/bin/env bash
# Hostile inputs, one of each class that once crashed, hung, overflowed or
# misreported: each must end within seconds with exit 2 and every stderr line
# in the form "microcomp: error: <location>: <field>: <message>" (never a
# signal, an internal error, a NaN or a run without end).
#   hostile_inputs.sh MICROCOMP SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$(realpath "$1")
src=$(realpath "$2")
work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
base=$src/validation/devices/le-single-stage.yaml
failures=0

mutate() {  # out from to: the built-in device with one substitution (\n allowed in to)
  python3 - "$base" "$2" "$3" >"$1" <<'PY'
import sys
text = open(sys.argv[1]).read()
old, new = sys.argv[2], sys.argv[3].replace('\\n', '\n')
if old not in text:
    sys.exit('hostile_inputs.sh: no "%s" in the device file' % old)
sys.stdout.write(text.replace(old, new, 1))
PY
}

expect() {  # class expected_exit command...
  local class=$1 want=$2
  shift 2
  timeout 60 "$@" >out.txt 2>err.txt
  local rc=$?
  local bad=""
  [ "$rc" -eq "$want" ] || bad="exit $rc, expected $want"
  if [ "$want" -eq 2 ] && [ -z "$bad" ]; then
    [ -s err.txt ] || bad="no message"
    grep -qv '^microcomp: error: ' err.txt && bad="a line not of the form 'microcomp: error: ...'"
    grep -Eqi "(^|[ (=:])-?(nan|inf)([ ),]|$)" err.txt && bad="a non-finite number in the message"
  fi
  if [ -n "$bad" ]; then
    echo "FAIL $class: $bad"
    sed 's/^/    /' err.txt | head -5
    failures=$((failures + 1))
  else
    echo "ok   $class (exit $rc): $(head -c 120 err.txt | head -1)"
  fi
}

open=$(printf '(%.0s' $(seq 14000))
close=$(printf ')%.0s' $(seq 14000))
mutate hole.yaml "seat_hole_radius: 0.5 mm" "seat_hole_radius: 1e-300 mm"
mutate nest.yaml "thickness: 0.21 mm   # Table 3-2, T_d" "thickness: 0.21 ${open}m${close}"
mutate power.yaml "thickness: 0.21 mm   # Table 3-2, T_d" "thickness: 0.21 (m^65536)^65536 m"
mutate power2.yaml "thickness: 0.21 mm   # Table 3-2, T_d" "thickness: 0.21 m^2147483647 m"
mutate overflow.yaml "thickness: 0.21 mm   # Table 3-2, T_d" "thickness: 1e300 Gm"
mutate viscosity.yaml "viscosity: 1.983e-5 Pa s" "viscosity: 1e-300 Pa s"
mutate infinite.yaml "thickness: 0.21 mm   # Table 3-2, T_d" "thickness: inf mm"
mutate key.yaml "  viscosity: 1.983e-5 Pa s" "  ? [a, b]\n  : 1\n  viscosity: 1.983e-5 Pa s"
{ printf 'name: bad\xff\n'; grep -v '^name:' "$base"; } >utf8.yaml
mutate arms.yaml "arms: 3  " "arms: 2147483647  "
mutate mesh.yaml "      arms: 3  " "      mesh_size: 1e-300 m\n      arms: 3  "
mutate mesh1.yaml "      arms: 3  " "      mesh_size: 1 um\n      arms: 3  "
mutate narrow.yaml "width: 0.163 mm}                # radial" "width: 1 nm}                # radial"
mutate two.yaml "  viscosity: 1.983e-5 Pa s" "  viscosity: 1.983e-5 Pa s\n  colour: red"
sed -i 's/plate_thickness: 100 um/plate_thickness: -100 um/' two.yaml
printf 'back_pressure [kPa],leak_flow [sccm]\n1,0.1\n2,1e300\n3,0.4\n' >huge.csv
printf 'back_pressure [kPa],leak_flow [sccm]\n1,0.1\n2,nan\n3,0.4\n' >nan.csv
printf '\xef\xbb\xbfback_pressure [kPa],leak_flow [sccm]\n1,0.1\n2,0.2\n3,0.4\n4,0.6\n' >bom.csv

expect "seat hole 1e-300 mm" 2 "$exe" extract hole.yaml -o o -q --no-plots
expect "14000 nested parentheses" 2 "$exe" extract nest.yaml -o o -q
expect "(m^65536)^65536" 2 "$exe" extract power.yaml -o o -q
expect "m^2147483647" 2 "$exe" extract power2.yaml -o o -q
expect "1e300 Gm" 2 "$exe" extract overflow.yaml -o o -q
expect "viscosity 1e-300 Pa s" 2 "$exe" extract viscosity.yaml -o o -q
expect "inf mm" 2 "$exe" extract infinite.yaml -o o -q
expect "a list as a key" 2 "$exe" extract key.yaml -o o -q
expect "invalid UTF-8 name" 2 "$exe" extract utf8.yaml -o o -q
expect "2147483647 arms" 2 "$exe" extract arms.yaml -o o -q
expect "mesh_size 1e-300 m" 2 "$exe" extract mesh.yaml -o o -q
expect "mesh_size 1 um" 2 "$exe" extract mesh1.yaml -o o -q
expect "arms 1 nm wide" 2 "$exe" extract narrow.yaml -o o -q
expect "two problems" 2 "$exe" extract two.yaml -o o -q
[ "$(wc -l <err.txt)" -eq 2 ] || { echo "FAIL two problems: not two lines"; failures=$((failures + 1)); }
expect "simulate --samples 2e9" 2 "$exe" simulate --samples 2000000000 -q --trace t.csv
expect "nested option" 2 "$exe" simulate --back-pressure "1 ${open}Pa${close}" -q --trace t.csv
expect "CSV cell 1e300" 2 "$exe" fit leak huge.csv -o f1
expect "CSV cell nan" 2 "$exe" fit leak nan.csv -o f2
expect "CSV with a byte-order mark" 0 "$exe" fit leak bom.csv -o f3
expect "a folder as the device" 2 "$exe" extract "$work" -o o -q
[ -e o ] && { echo "FAIL: a refused input left a results folder"; failures=$((failures + 1)); }
echo "$failures failure(s)"
exit $((failures > 0))
