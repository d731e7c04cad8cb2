#!/usr/bin/env bash
# Installs the Debian 12 packages of scripts/packages.txt (as root; `sudo` is used if not root).
#   install-deps.sh build   the [build] section: what building and running the daemon needs
#   install-deps.sh [all]   every section (build and test)
# Packages already installed are left as they are; apt-get update runs only when something is
# missing (so a second run takes a second).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
what=${1:-all}
case "$what" in
  build|all) ;;
  *) echo "usage: $0 [build|all]" >&2; exit 1 ;;
esac

# The package names of the wanted sections (a line [NAME] starts a section).
packages() {
  awk -v want="$what" '
    /^[[:space:]]*#/ || /^[[:space:]]*$/ { next }
    /^\[[a-z]+\][[:space:]]*$/ { section = substr($1, 2, length($1) - 2); next }
    section == "" { printf "packages.txt: package %s before any [section]\n", $1 > "/dev/stderr"; exit 1 }
    want == "all" || section == want { print $1 }
  ' "$here/packages.txt"
}
mapfile -t pkgs < <(packages)
[ ${#pkgs[@]} -gt 0 ] || { echo "install-deps: no packages in section '$what' of $here/packages.txt" >&2; exit 1; }

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages ($what) are installed"
  exit 0
fi
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${#missing[@]} of ${#pkgs[@]} packages ($what): ${missing[*]}"
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
