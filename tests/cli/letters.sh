# SPDX-License-Identifier: BSD-2-Clause
# letters.sh -- one meaning per option letter (README, "Options: one letter,
# one meaning").  Every letter of every tool's getopt string is either in
# the README's first table, in a row that lists the tool, with the row's
# argument (the tool's -h shows "-X ARG"), or in its second table (the
# tools' own letters, none of them a first-table letter), or an old
# spelling of its history table (the tool's source gives it a note); a
# first-table letter takes an argument in every tool or in none.  Then the
# old spellings: each still works, with a note on stderr, and gives what
# the new letter gives; the two that changed meaning are refused.
. "$TESTDIR/../lib.sh"
ROOT=$(cd "$TESTDIR/../.." && pwd)
command -v python3 > /dev/null || skip "python3 missing"
for t in mkmodel fesgen simulate momentarm isometric imu2angles gaitfit invdyn markerik scalemodel mskview; do
	"$t" -h > "$t.help" || die "$t -h"
done
python3 - "$ROOT" > check.txt 2>&1 <<'PY' || die "letters: $(cat check.txt)"
import re, sys, os
root = sys.argv[1]
readme = open(os.path.join(root, 'README.md')).read()
sec = readme.split('## Options: one letter, one meaning', 1)
if len(sec) < 2: sys.exit('README: no section "Options: one letter, one meaning"')
sec = sec[1].split('\n## ', 1)[0]
tables, cur = [], None
for line in sec.split('\n'):
    if line.startswith('|'):
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        if cur is None: cur = []; tables.append(cur); continue   # the header
        if set(''.join(cells)) <= set('-: '): continue
        cur.append(cells)
    else: cur = None
if len(tables) != 3: sys.exit('README: %d tables in the options section, want 3 (shared, own, history)' % len(tables))
shared, own, hist = tables
tools = [f[:-2] for f in sorted(os.listdir(os.path.join(root, 'tools'))) if f.endswith('.c')]
optstr, src = {}, {}
for t in tools:
    src[t] = open(os.path.join(root, 'tools', t + '.c')).read()
    m = re.search(r'getopt\(argc, argv, "([^"]*)"', src[t])
    if not m: sys.exit('tools/%s.c: no getopt string' % t)
    g, i, o = m.group(1), 0, {}
    while i < len(g):
        arg = i + 1 < len(g) and g[i + 1] == ':'
        o[g[i]] = arg; i += 2 if arg else 1
    optstr[t] = o
err = []
def tl(s): return [x.strip() for x in s.split(',') if x.strip()]
S = {}   # letter -> (argument names, tools)
for c in shared:
    ms = re.findall(r'`-([A-Za-z])(?: ([^`]+))?`', c[0])
    if not ms or len({m[0] for m in ms}) != 1: err.append('first table: bad cell %r' % c[0]); continue
    L = ms[0][0]
    if L in S: err.append('-%s: two rows in the first table' % L)
    S[L] = ([m[1] for m in ms], tl(c[2]))
O = {}
for c in own:
    m = re.fullmatch(r'`-([A-Za-z])`', c[0])
    if not m: err.append('second table: bad cell %r' % c[0]); continue
    L = m.group(1)
    if L in S: err.append('-%s: in both tables' % L)
    if L in O: err.append('-%s: two rows in the second table' % L)
    O[L] = set()
    for part in c[1].split(';'):
        if ':' not in part: err.append('-%s: %r names no tool' % (L, part)); continue
        O[L] |= set(tl(part.split(':', 1)[0]))
old = {}
for c in hist:
    old[c[0]] = set(re.findall(r'`-([A-Za-z])`', c[1]))
for t in tools:
    help = open(t + '.help').read()
    for L, arg in optstr[t].items():
        if L in old.get(t, ()) and not (L in S and t in S[L][1]) and not (L in O and t in O[L]):
            # an old spelling (the history table): the source gives it its note
            if not re.search(r"tool_old_letter\('%s'|\{ '%s', '|case '%s':.*(deprecated|refused)" % (L, L, L), src[t]):
                err.append('%s -%s: an old spelling without its note (tool_old_letter)' % (t, L))
            continue
        if L in S:
            names, users = S[L]
            if t not in users: err.append('%s -%s: the first table gives -%s to %s only' % (t, L, L, ', '.join(users)))
            elif names[0] and not any(re.search(r'-%s %s(?![\w:])' % (L, re.escape(n)), help) for n in names):
                err.append('%s -%s: its -h does not show -%s %s' % (t, L, L, ' or '.join(names)))
            elif not names[0] and not re.search(r'-[A-Za-z]*%s' % L, help):
                err.append('%s -%s: not in its -h' % (t, L))
        elif L in O:
            if t not in O[L]: err.append('%s -%s: not in the second table\'s row of -%s' % (t, L, L))
            if not re.search(r'-[A-Za-z]*%s\b' % L, help): err.append('%s -%s: not in its -h' % (t, L))
        else:
            err.append('%s -%s: in neither table' % (t, L))
for L, (names, users) in S.items():
    kinds = set()
    for t in users:
        if t not in optstr: err.append('-%s: no tool %s' % (L, t)); continue
        if L not in optstr[t]: err.append('-%s: the first table lists %s, which has no -%s' % (L, t, L)); continue
        kinds.add(optstr[t][L])
    if len(kinds) > 1: err.append('-%s: an argument in some tools, a flag in others' % L)
    if kinds and (names[0] != '') != kinds.pop(): err.append('-%s: the table\'s argument does not match the tools\'' % L)
for L, users in O.items():
    for t in users:
        if t in optstr and L not in optstr[t]: err.append('-%s: the second table lists %s, which has no -%s' % (L, t, L))
for t, ls in old.items():
    for L in ls:
        if t in optstr and L not in optstr[t]: err.append('%s: old spelling -%s is not accepted' % (t, L))
if err: sys.exit('\n'.join(err))
print('%d shared letters, %d own, %d tools' % (len(S), len(O), len(tools)))
PY
pass "one meaning per letter: $(cat check.txt)"

# old spellings: a note on stderr, the new letter's output (the provenance
# line, which quotes the command, aside)
same() { # LABEL OLD-CMD -- NEW-CMD
	lab=$1; shift; o=""; while [ "$1" != -- ]; do o="$o '$1'"; shift; done; shift
	eval "$o" > old.out 2> old.err || die "$lab: old spelling fails: $(cat old.err)"
	"$@" > new.out 2> new.err || die "$lab: new spelling fails: $(cat new.err)"
	grep -q "note: -.* is deprecated" old.err || die "$lab: no note on stderr: $(cat old.err)"
	[ -s new.err ] && die "$lab: the new spelling writes to stderr: $(cat new.err)"
	sed 1d old.out > a.out; sed 1d new.out > b.out
	[ -s b.out ] && cmp -s a.out b.out || die "$lab: old and new outputs differ"
	pass "$lab"
}
same "momentarm -c -L = -j -S" momentarm -c knee_angle_r -r 0:30:10 -M bflh_r -L -- momentarm -j knee_angle_r -r 0:30:10 -M bflh_r -S
same "isometric -c = -j" isometric -c knee_angle_r -r 0:30:30 -M bflh_r -- isometric -j knee_angle_r -r 0:30:30 -M bflh_r
same "mkmodel -c -R = -n -S" mkmodel -s -c -P 0.1 -R 3 default -- mkmodel -s -n -P 0.1 -S 3 default
same "fesgen -r -C = -E -Y" fesgen -M soleus -P 1 -r 0.1 -t 0.2 -d 0.05 -S -- fesgen -M soleus -P 1 -E 0.1 -t 0.2 -d 0.05 -S
same "fesgen -C -k = -Y -N" fesgen -G normal -C 1 -d 0.1 -M soleus -k natural -- fesgen -G normal -Y 1 -d 0.1 -M soleus -N natural
same "gaitfit -r = -f" gaitfit -r normal "$MSK_SHAREDIR/data/gait_normal.tsv" -- gaitfit -f normal "$MSK_SHAREDIR/data/gait_normal.tsv"
# -k and -S changed meaning in gaitfit: the old uses are refused, not misread
expect_fail 2 "-S: the seed is a whole number, found '0.002' (the step is -k)" gaitfit -F -f normal -n 0 -S 0.002 -o x.tsv
expect_fail 2 "-k applies to the fit mode only (-F) (the band's half-width, once -k, is -D)" gaitfit -f normal -k 0.05 "$MSK_SHAREDIR/data/gait_normal.tsv"
