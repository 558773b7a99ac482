#!/bin/sh
# tests/test_install.sh - make install and make uninstall into scratch
# directories (issue 12):
#   tests/test_install.sh        (from the top of the tree; make test runs it)
# installs with PREFIX=<scratch>, checks the header and photorod.pc (version
# from PHOTOROD_VERSION, Cflags, Libs), builds tests/install_user.c outside the
# tree with `pkg-config --cflags --libs photorod` alone (skipped without
# pkg-config) and runs it; then a DESTDIR staging install with
# PREFIX=/usr/local; then make uninstall of both. MAKE and CC are taken from
# the environment (the Makefile passes its own).
set -u
MAKE=${MAKE:-make}
CC=${CC:-cc}
top=$(pwd)
dir=$(mktemp -d "${TMPDIR:-/tmp}/photorod_install.XXXXXX") || exit 1
trap 'rm -rf "$dir"' EXIT
fail=0
version=$(sed -n 's/^#define PHOTOROD_VERSION "\(.*\)"$/\1/p' photorod.h)

check() { # check NAME CONDITION...
    name=$1; shift
    if "$@"; then echo "ok   install: $name"; else echo "FAIL install: $name"; fail=1; fi
}
has_line() { grep -qxF "$2" "$1"; } # has_line FILE LINE

check "PHOTOROD_VERSION found in photorod.h ($version)" test -n "$version"
p=$dir/prefix
"$MAKE" -s --no-print-directory -C "$top" install PREFIX="$p" > /dev/null
pc=$p/lib/pkgconfig/photorod.pc
check "header installed into PREFIX/include" cmp -s photorod.h "$p/include/photorod.h"
check "photorod.pc installed into PREFIX/lib/pkgconfig" test -f "$pc"
check "photorod.pc: prefix=PREFIX" has_line "$pc" "prefix=$p"
check "photorod.pc: includedir=\${prefix}/include" has_line "$pc" 'includedir=${prefix}/include'
check "photorod.pc: Version: $version" has_line "$pc" "Version: $version"
check "photorod.pc: Cflags: -I\${includedir}" has_line "$pc" 'Cflags: -I${includedir}'
check "photorod.pc: Libs: -lm" has_line "$pc" "Libs: -lm"

if command -v pkg-config > /dev/null 2>&1; then
    PKG_CONFIG_PATH=$p/lib/pkgconfig
    export PKG_CONFIG_PATH
    check "pkg-config --modversion photorod = $version" test "$(pkg-config --modversion photorod)" = "$version"
    flags=$(pkg-config --cflags --libs photorod)
    check "pkg-config --cflags --libs photorod = -I$p/include -lm" test "$(echo $flags)" = "-I$p/include -lm"
    cp tests/install_user.c "$dir/user.c"
    (cd "$dir" && $CC -std=c99 -Wall -Wextra -pedantic -Werror -o user user.c $flags) > "$dir/cc.log" 2>&1
    check "a program builds with the pkg-config flags alone" test -x "$dir/user"
    test -x "$dir/user" || cat "$dir/cc.log"
    check "and runs, printing the version" test "$("$dir/user" 2>&1)" = "$version"
    unset PKG_CONFIG_PATH
else
    echo "skip install: the pkg-config build (no pkg-config; the files above are checked)"
fi

s=$dir/stage
"$MAKE" -s --no-print-directory -C "$top" install DESTDIR="$s" PREFIX=/usr/local > /dev/null
check "DESTDIR: header under DESTDIR/usr/local/include" cmp -s photorod.h "$s/usr/local/include/photorod.h"
check "DESTDIR: photorod.pc says prefix=/usr/local" has_line "$s/usr/local/lib/pkgconfig/photorod.pc" "prefix=/usr/local"

"$MAKE" -s --no-print-directory -C "$top" uninstall PREFIX="$p" > /dev/null
"$MAKE" -s --no-print-directory -C "$top" uninstall DESTDIR="$s" PREFIX=/usr/local > /dev/null
check "make uninstall removes the header" test ! -e "$p/include/photorod.h"
check "make uninstall removes photorod.pc" test ! -e "$pc"
check "make uninstall with DESTDIR removes the header" test ! -e "$s/usr/local/include/photorod.h"
check "make uninstall with DESTDIR removes photorod.pc" test ! -e "$s/usr/local/lib/pkgconfig/photorod.pc"
exit $fail
