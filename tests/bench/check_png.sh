#!/bin/sh
# check_png.sh FILE MIN_WIDTH MIN_HEIGHT MIN_BYTES: FILE is a PNG (signature and IHDR chunk) of at
# least MIN_WIDTH x MIN_HEIGHT pixels and MIN_BYTES bytes; prints what it found, exit 1 otherwise.
f=$1
[ -s "$f" ] || { echo "check_png: $f: missing or empty"; exit 1; }
sig=$(od -An -tx1 -N8 "$f" | tr -d ' \n')
[ "$sig" = 89504e470d0a1a0a ] || { echo "check_png: $f: not a PNG (signature $sig)"; exit 1; }
ihdr=$(od -An -c -j12 -N4 "$f" | tr -d ' \n')
[ "$ihdr" = IHDR ] || { echo "check_png: $f: no IHDR chunk first"; exit 1; }
w=$(od -An -tu1 -j16 -N4 "$f" | awk '{print (($1*256+$2)*256+$3)*256+$4}')
h=$(od -An -tu1 -j20 -N4 "$f" | awk '{print (($1*256+$2)*256+$3)*256+$4}')
bytes=$(wc -c < "$f" | tr -d ' ')
echo "check_png: $f: ${w}x${h}, $bytes bytes"
[ "$w" -ge "$2" ] && [ "$h" -ge "$3" ] && [ "$bytes" -ge "$4" ] || { echo "check_png: $f: smaller than ${2}x${3}, $4 bytes"; exit 1; }
