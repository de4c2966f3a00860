#!/bin/sh
# Turn the uncommented lines of a Config.sh into a C header.
#   make_config.sh Config.sh > config.h
# "FLAG" becomes "#define FLAG", "FLAG=value" becomes "#define FLAG value", and
# MFMSPH_CONFIG_LINES holds the flags as one string, which the binary prints and
# writes into every snapshot.
set -eu
cfg=$1
flags=$(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$cfg" | grep -v '^$' || true)
echo "/* Generated from $cfg by src/make_config.sh; do not edit. */"
echo "#ifndef MFMSPH_CONFIG_H"
echo "#define MFMSPH_CONFIG_H"
for f in $flags; do
  case "$f" in
    *[!A-Za-z0-9_=.+-]*) echo "make_config.sh: $cfg: bad flag '$f'" >&2; exit 1 ;;
  esac
  name=${f%%=*}
  if [ "$name" = "$f" ]; then echo "#define $name"; else echo "#define $name ${f#*=}"; fi
done
printf '#define MFMSPH_CONFIG_LINES "'
for f in $flags; do printf '%s\\n' "$f"; done
printf '"\n'
echo "#endif"
