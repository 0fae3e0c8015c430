#!/bin/sh
# irid devices: lists the device, rejects a bad selection with the valid
# range, and fails (does not skip) when there is no OpenCL device at all.
irid="$1"
fail=0 pass=0
check() { if eval "$2"; then pass=$((pass+1)); else echo "FAIL: $1"; fail=$((fail+1)); fi; }

out=$("$irid" devices 2>&1); rc=$?
echo "$out"
check "irid devices exits 0" '[ $rc -eq 0 ]'
check "irid devices lists a CPU device with its compute units" 'echo "$out" | grep -Eq "^0 .* CPU +[0-9]+ "'

out=$(IRID_DEVICE=99 "$irid" devices 2>&1); rc=$?
echo "$out"
check "IRID_DEVICE=99 exits non-zero" '[ $rc -ne 0 ]'
check "IRID_DEVICE=99 names the valid range" 'echo "$out" | grep -q "valid range is 0\.\."'

out=$("$irid" --device 7 devices 2>&1); rc=$?
check "--device 7 exits non-zero" '[ $rc -ne 0 ]'

empty=$(mktemp -d)
out=$(OCL_ICD_VENDORS="$empty" "$irid" devices 2>&1); rc=$?
echo "$out"
rmdir "$empty"
check "no OpenCL device is a failure, not a skip" '[ $rc -ne 0 ]'
check "no OpenCL device says so" 'echo "$out" | grep -qi "no OpenCL device"'

out=$("$irid" selftest 2>&1); rc=$?
check "irid selftest passes" '[ $rc -eq 0 ] && echo "$out" | grep -q "all checks passed"'

echo "cli_devices: $pass passed, $fail failed"
[ $fail -eq 0 ]
