#!/usr/bin/env bash
# The robot's package, installed the way dpkg installs it, into a clean root:
#   package_test.sh BUILD_DIR WORK_DIR
# builds llrr-controller_<version>_amd64.deb from BUILD_DIR with cpack, installs it with
# `dpkg --root` (maintainer scripts run against that root), then checks the files, the
# conffiles, the service account, the unit (`systemd-analyze verify`), that Depends covers
# every library the program needs, and that `llrr-controller --check` runs and fails cleanly
# where there is no can0. Exit 0 only if every check passed; each failure is printed.
set -uo pipefail
build=$1
work=$2
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
pass() { echo "ok:   $*"; }

rm -rf "$work" && mkdir -p "$work/out"
if ! cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work/out" >"$work/cpack.log" 2>&1; then
  cat "$work/cpack.log"; echo "FAIL: cpack"; exit 1
fi
version=$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")
deb="$work/out/llrr-controller_${version}_amd64.deb"
[[ -f $deb ]] && pass "package $(basename "$deb")" || { ls "$work/out"; fail "no $deb"; exit 1; }

# Contents: the program, the board as conffiles, the service, the CAN bring-up, the account.
contents=$(dpkg-deb --contents "$deb" | awk '{print $NF}' | sed 's#^\./#/#')
for f in /usr/bin/llrr-controller /usr/bin/llrr-rtcheck /etc/llrr/board.yaml /etc/llrr/robot.yaml /etc/llrr/can.yaml \
         /etc/llrr/llrr.dbc /etc/llrr/patient.yaml /lib/systemd/system/llrr-controller@.service \
         /lib/systemd/network/80-llrr-can0.network /lib/systemd/network/80-llrr-can0.link \
         /usr/lib/sysusers.d/llrr.conf /usr/share/doc/llrr-controller/copyright; do
  grep -qx "$f" <<<"$contents" && pass "contains $f" || fail "missing $f"
done
# Nothing of the simulator, the host tools or the tests is released to the robot.
for f in llrr-firmware llrr-drive-emu llrr-sim llrr-report llrr-faultcampaign; do
  grep -q "/$f\$" <<<"$contents" && fail "ships $f" || pass "does not ship $f"
done
conffiles=$(dpkg-deb --ctrl-tarfile "$deb" | tar -xOf - ./conffiles)
for f in board.yaml robot.yaml can.yaml llrr.dbc patient.yaml; do
  grep -qx "/etc/llrr/$f" <<<"$conffiles" && pass "conffile /etc/llrr/$f" || fail "/etc/llrr/$f is not a conffile"
done

# Install into an empty root: dpkg's own database, nothing else.
root="$work/root"
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/triggers" "$root/etc"
: >"$root/var/lib/dpkg/status"
if dpkg --root="$root" --log=/dev/null --force-not-root --force-depends --force-script-chrootless \
     -i "$deb" >"$work/dpkg.log" 2>&1; then
  pass "dpkg --root installed it"
else
  cat "$work/dpkg.log"; fail "dpkg --root -i"
fi
status=$(dpkg --root="$root" -s llrr-controller 2>/dev/null | sed -n 's/^Status: //p')
[[ $status == "install ok installed" ]] && pass "dpkg status: $status" || fail "dpkg status: '$status'"
grep -q '^llrr:x:[0-9]*:[0-9]*:.*:/var/lib/llrr:' "$root/etc/passwd" 2>/dev/null \
  && pass "account llrr created by postinst" || fail "no llrr account in $root/etc/passwd"

# Depends must name the package of every library the program is linked with: each NEEDED
# library as the dynamic loader resolves it here, and the package that owns that file.
depends=$(dpkg-deb --field "$deb" Depends)
depends_names=$(sed 's/([^)]*)//g; s/,/\n/g' <<<"$depends" | tr -d ' ')
needed=$(readelf -d "$root/usr/bin/llrr-controller" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
[[ -n $needed ]] || fail "readelf found no NEEDED libraries"
for soname in $needed; do
  path=$(ldd "$root/usr/bin/llrr-controller" | awk -v so="$soname" '$1 == so {print $3}')
  pkg=""
  for candidate in "$path" "$(readlink -f "$path")" "${path/#\/usr\/lib\//\/lib\/}" "${path/#\/lib\//\/usr\/lib\/}"; do
    [[ -n $candidate ]] || continue
    pkg=$(dpkg -S "$candidate" 2>/dev/null | head -1 | cut -d: -f1)
    [[ -n $pkg ]] && break
  done
  if [[ -z $pkg ]]; then
    fail "no host package owns $soname ($path)"
  elif grep -qxF "$pkg" <<<"$depends_names"; then
    pass "Depends has $pkg ($soname)"
  else
    fail "$soname comes from $pkg, which Depends lacks: $depends"
  fi
done

# The unit, checked by systemd against the installed root (the host's own units supply the
# targets it orders itself after).
mkdir -p "$root/lib/systemd/system"
cp -an /lib/systemd/system/. "$root/lib/systemd/system/" 2>/dev/null
if systemd-analyze verify --root="$root" llrr-controller@cpm-knee.service >"$work/verify.log" 2>&1; then
  pass "systemd-analyze verify llrr-controller@cpm-knee.service"
else
  cat "$work/verify.log"; fail "systemd-analyze verify"
fi

# --check without can0: it must run, fail (exit 1) and say why, never crash.
"$root/usr/bin/llrr-controller" --check --board "$root/etc/llrr/board.yaml" >"$work/check.out" 2>&1
rc=$?
cat "$work/check.out"
[[ $rc -eq 1 ]] && pass "--check exit 1 without can0" || fail "--check exit $rc, want 1"
grep -q "^FAIL  can0 present: no interface 'can0'" "$work/check.out" && pass "--check names can0" \
  || fail "--check does not report the missing can0"
grep -qE "^check: [0-9]+ passed, [1-9][0-9]* failed$" "$work/check.out" && pass "--check tally" \
  || fail "--check has no tally line"

echo "package test: $failures failure(s)"
exit $((failures > 0))
