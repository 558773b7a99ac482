#!/bin/sh
# development only: assemble photorod.h from its parts
cd "$(dirname "$0")" || exit 1
parts=""
for f in p0_top.h quat_decl.h band_decl.h section_decl.h rod_decl.h p1_mid.h quat_impl.h band_impl.h section_impl.h rod_impl.h p2_end.h; do
  [ -f "$f" ] && parts="$parts $f"
done
cat $parts > ../photorod.h.new && mv ../photorod.h.new ../photorod.h
