# SPDX-License-Identifier: BSD-2-Clause
# lcmlog.sh -- write LCM logs and messages byte by byte in the tool tests
# (source it after lib.sh).  The log format is LCM's lcm/eventlog.c: each
# event is the sync word 0xEDA1DA01, the event number and a timestamp in us
# (int64), the channel length and the data length (int32), the channel, the
# data; a message is its 8-byte fingerprint, then its fields (int64, double,
# int32; a string is an int32 length counting its NUL, then the bytes and
# the NUL); all big-endian.  Only POSIX printf (octal escapes) and od.

# oct B...: the bytes B (0..255)
oct() { for b_ in "$@"; do printf "\\$(printf %03o "$b_")"; done; }
be32() { v_=$(( $1 & 0xffffffff )); oct $(( v_ >> 24 & 255 )) $(( v_ >> 16 & 255 )) $(( v_ >> 8 & 255 )) $(( v_ & 255 )); }
be64() { v_=$(( $1 )); oct $(( v_ >> 56 & 255 )) $(( v_ >> 48 & 255 )) $(( v_ >> 40 & 255 )) $(( v_ >> 32 & 255 )) \
	$(( v_ >> 24 & 255 )) $(( v_ >> 16 & 255 )) $(( v_ >> 8 & 255 )) $(( v_ & 255 )); }
# dbl X: a double given by its IEEE 754 bits (0x3FE0000000000000 = 0.5)
dbl() { be64 "$1"; }
# str S: an LCM string (length with the NUL, the bytes, the NUL)
str() { be32 $(( ${#1} + 1 )); printf '%s' "$1"; oct 0; }
# event N CHAN FILE: event N of a log, on CHAN, the bytes of FILE as its data
event() { be32 0xEDA1DA01; be64 "$1"; be64 $(( $1 * 1000 )); be32 ${#2}; be32 "$(wc -c < "$3")"; printf '%s' "$2"; cat "$3"; }
# fingerprint LOG: the first 8 data bytes of the first event of LOG, as numbers for oct
fingerprint() {
	cl_=$(od -An -tu1 -j 20 -N 4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
	od -An -tu1 -j $(( 28 + cl_ )) -N 8 "$1"
}
