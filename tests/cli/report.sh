#!/usr/bin/env bash
# `hexsim report`: a short real run (the services over DDS, loopback-only configuration), then
# its report, opened in a real browser (headless Chromium, from file://, with the network off):
# no script error, every chart drawn with ink on its canvas, and a screenshot whose pixels show
# coloured lines. The page needs nothing outside its folder (dygraphs copied in, data inlined),
# says what ran (scenario, controller and gains, integrator, settings, version and commit,
# dates), rounds its numbers (no 1e-16, no six-decimal wall time), shows hold figures for a
# hover and step figures only for a loop that steps, and `hexsim run`'s closing table has the
# page's columns in the page's order. Columns are found by name: a folder whose state.csv has its
# columns reversed gives the same ranges. Bad input: the message names the file and what is
# missing, and the exit status is 1.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
cd "$(dirname "$0")/../.."
export CYCLONEDDS_URI="file://$(pwd)/config/cyclonedds-loopback.xml"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-report.XXXXXX"); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }
CHROMIUM=$(command -v chromium || command -v chromium-browser || true)

"$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=2 --out "$TMP/r" > "$TMP/r.out" 2> "$TMP/run.err" \
  || { cat "$TMP/run.err" >&2; fail "hexsim run failed"; exit 1; }
"$HEXSIM" report "$TMP/r" > "$TMP/report.out" 2> "$TMP/report.err" || { cat "$TMP/report.err" >&2; fail "hexsim report failed"; }
grep -q "report: $TMP/r/report.html (9 plots)" "$TMP/report.out" || fail "hexsim report did not say where the report is"
cmp -s "$TMP/r/dygraphs/dygraph.min.js" /usr/share/javascript/dygraphs/dygraph.min.js || fail "dygraphs not copied"

# a loop that steps: the roll step of the paper's Table 6, in process
"$HEXSIM" run scenarios/paper-table-6-roll.yaml --inprocess --set run.duration=6 --out "$TMP/s" \
  > "$TMP/s.out" 2> "$TMP/s.err" || { cat "$TMP/s.err" >&2; fail "the step run failed"; }

# open a page in headless Chromium: its DOM after the scripts ran, and a screenshot
browse() {   # browse HTML PREFIX
  local flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
    --disable-background-networking --disable-component-update --disable-sync
    --window-size=1100,6000)
  rm -rf "$TMP/profile"
  timeout 120 "$CHROMIUM" "${flags[@]}" --user-data-dir="$TMP/profile" --dump-dom "file://$1" \
    > "$2.dom" 2> "$2.log"
  rm -rf "$TMP/profile"
  timeout 120 "$CHROMIUM" "${flags[@]}" --user-data-dir="$TMP/profile" --screenshot="$2.png" \
    "file://$1" >> "$2.log" 2>&1
}

python3 - "$TMP" <<'PY' || fail "the report is not right (above)"
import html.parser, os, re, sys
tmp = sys.argv[1]
bad = []

class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.charts, self.attrs = [], [], {}
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.links += [v for k, v in attrs if k in ('src', 'href') and v]
        if tag == 'div' and a.get('class') == 'chart':
            self.charts.append(a)
        if tag in ('html', 'body'):
            self.attrs.update({k: v for k, v in attrs})

def cells(page, heading):
    """the text of every cell of the table under a heading"""
    m = re.search(r'<h2>%s</h2>.*?<table>(.*?)</table>' % re.escape(heading), page, re.S)
    return re.findall(r'<td>(.*?)</td>', m.group(1), re.S) if m else None

for run, want_steps in (('r', []), ('s', ['roll'])):
    d = os.path.join(tmp, run)
    page = open(os.path.join(d, 'report.html')).read()
    p = Page()
    p.feed(page)
    for link in p.links:
        if '://' in link or link.startswith('/'):
            bad.append('%s: links outside its folder: %s' % (run, link))
        elif not link.startswith('#') and not os.path.exists(os.path.join(d, link)):
            bad.append('%s: links a missing file: %s' % (run, link))
    if '.csv"' in page or 'fetch(' in page or 'XMLHttpRequest' in page:
        bad.append('%s: the page loads its data instead of holding it' % run)
    for want in ('controller', 'gains and settings', 'kc <code>', 'integrator', 'settings',
                 'version', 'commit', 'run finished', 'report written', 'Ranges over the run'):
        if want not in page:
            bad.append('%s: the header lacks "%s"' % (run, want))
    if 'reference' not in page or '"altitude reference"' not in page or '"roll reference"' not in page:
        bad.append('%s: no reference lines' % run)
    # rounding: no exponents, no long decimals, no "-0" in any table cell, wall time to 0.01 s
    for c in re.findall(r'<td>([-0-9.eE+]+)</td>', page):
        if 'e' in c.lower() or len(c.split('.')[-1]) > 6 or re.fullmatch(r'-0(\.0*)?', c):
            bad.append('%s: badly rounded number %s' % (run, c))
            break
    wall = re.search(r'<th>wall time</th><td>([0-9.]+) s', page)
    if not wall or len(wall.group(1).split('.')[-1]) > 2:
        bad.append('%s: wall time not rounded: %s' % (run, wall and wall.group(1)))
    steps = cells(page, 'Step responses')
    holds = cells(page, 'Holds')
    step_loops = [steps[i] for i in range(0, len(steps), 9)] if steps else []
    hold_loops = [holds[i] for i in range(0, len(holds), 6)] if holds else []
    if step_loops != want_steps:
        bad.append('%s: step figures for %s, expected %s' % (run, step_loops, want_steps))
    if sorted(hold_loops + step_loops) != sorted(['altitude', 'roll', 'pitch', 'yaw']):
        bad.append('%s: holds %s' % (run, hold_loops))
    if steps and '-' in (steps[2], steps[5], steps[6]):
        bad.append('%s: the step row lacks its step, rise time or overshoot: %s' % (run, steps))
    # hexsim run's closing table: the page's columns in the page's order
    out = open(os.path.join(tmp, run + '.out')).read()
    if 'hold      unit  reference  largest |error|  RMS error  final error' not in out and run == 'r':
        bad.append('r: closing table not like the page:\n' + out)
    if run == 's' and not re.search(r'^step +unit +step +at \(s\) +response time \(s\) +rise time \(s\) +'
                                    r'overshoot \(%\) +steady-state error +largest \|error\|', out, re.M):
        bad.append('s: closing step table not like the page:\n' + out)
print('\n'.join(bad) if bad else 'the pages are self-contained, say what ran, and round their numbers')
sys.exit(1 if bad else 0)
PY

[ -n "$CHROMIUM" ] || { fail "no chromium (scripts/install-deps installs it)"; exit 1; }

for run in r s; do
  browse "$TMP/$run/report.html" "$TMP/$run-browser"
  python3 - "$TMP/$run-browser" <<'PY' || fail "$run: the browser check failed (above)"
import re, struct, sys, zlib
prefix = sys.argv[1]
dom = open(prefix + '.dom').read()
log = open(prefix + '.log').read()
bad = []

def png_rows(data):
    """decode an 8-bit, non-interlaced PNG into rows of pixels (bytes), checking every chunk"""
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise ValueError('no PNG signature')
    pos, idat, ihdr = 8, b'', None
    while pos < len(data):
        n, typ = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if zlib.crc32(typ + body) != struct.unpack('>I', data[pos + 8 + n:pos + 12 + n])[0]:
            raise ValueError('bad CRC in chunk %r' % typ)
        if typ == b'IHDR':
            ihdr = struct.unpack('>IIBBBBB', body)
        elif typ == b'IDAT':
            idat += body
        pos += 12 + n
    w, h, depth, ctype, _, _, interlace = ihdr
    if depth != 8 or interlace != 0 or ctype not in (0, 2, 4, 6):
        raise ValueError('unexpected PNG format %r' % (ihdr,))
    bpp = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev, rows = bytearray(stride), []
    for y in range(h):
        f, cur = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(bpp, stride):
                cur[i] = (cur[i] + cur[i - bpp]) & 255
        elif f == 2:
            cur = bytearray((a + b) & 255 for a, b in zip(cur, prev))
        elif f == 3:
            for i in range(stride):
                cur[i] = (cur[i] + (((cur[i - bpp] if i >= bpp else 0) + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a, b = (cur[i - bpp] if i >= bpp else 0), prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                cur[i] = (cur[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        elif f != 0:
            raise ValueError('bad filter type %d in row %d' % (f, y))
        rows.append(bytes(cur))
        prev = cur
    return w, h, bpp, rows

def coloured_rows(path):
    """rows of the screenshot that hold coloured (plot-line) pixels, and the fraction coloured"""
    w, h, bpp, rows = png_rows(open(path, 'rb').read())
    hit, total = [], 0
    for y, r in enumerate(rows):
        n = sum(1 for i in range(0, len(r) - bpp + 1, bpp * 2)
                if max(r[i:i + 3]) - min(r[i:i + 3]) > 80)
        total += n
        if n:
            hit.append(y)
    return w, h, hit, 2.0 * total / (w * h)

m = re.search(r'<html[^>]*data-js-errors="(\d+)"', dom)
if not m:
    bad.append('the page did not run its first script (no data-js-errors)')
elif m.group(1) != '0':
    bad.append('%s script errors: %s' % (m.group(1), re.search(r'data-js-error="([^"]*)"', dom).group(1)))
if re.search(r'Uncaught', log):
    bad.append('script errors in the browser log: %s' % [l for l in log.splitlines() if 'Uncaught' in l][:3])
charts = re.findall(r'<div class="chart" id="chart-([a-z]+-\d)"[^>]*data-ink="(\d+)"', dom)
n_divs = len(re.findall(r'<div class="chart"', dom))
body = re.search(r'<body data-charts="(\d+)" data-charts-inked="(\d+)"', dom)
if not body or n_divs < 9 or body.group(1) != str(n_divs) or body.group(2) != str(n_divs):
    bad.append('charts: %d on the page, drawn and inked: %s' % (n_divs, body and body.groups()))
blank = [c for c, ink in charts if int(ink) < 200]
if len(charts) != n_divs or blank:
    bad.append('blank charts: %s (%d of %d measured)' % (blank, len(charts), n_divs))
# the screenshot: the charts' lines are there as coloured pixels, over most of the page's height
w, h, hit, frac = coloured_rows(prefix + '.png')
bands = len({y // 200 for y in hit})
if frac < 0.002 or bands < 10:
    bad.append('screenshot %dx%d: %.2f %% coloured pixels in %d bands of 200 rows' % (w, h, 100 * frac, bands))
print('%s: %d charts, least ink %d px; screenshot %dx%d, %.2f %% coloured, %d bands' % (
    prefix.rsplit('/', 1)[1], len(charts), min((int(i) for _, i in charts), default=0), w, h,
    100 * frac, bands))
print('\n'.join(bad))
sys.exit(1 if bad else 0)
PY
done

# columns by name, not position: state.csv with its columns reversed gives the same ranges
mkdir -p "$TMP/rev"
cp "$TMP/r/summary.json" "$TMP/r/scenario.yaml" "$TMP/r/arm.csv" "$TMP/r/command.csv" "$TMP/rev/"
awk -F, -v OFS=, '{ for (i = NF; i > 1; i--) printf "%s,", $i; print $1 }' "$TMP/r/state.csv" > "$TMP/rev/state.csv"
"$HEXSIM" report "$TMP/rev" --quiet > "$TMP/rev.out" 2>&1 || { cat "$TMP/rev.out" >&2; fail "report of the reversed state.csv failed"; }
[ -s "$TMP/rev.out" ] && fail "--quiet printed: $(cat "$TMP/rev.out")"
ranges() { sed -n '/Ranges over the run/,/<\/table>/p' "$1"; }
cmp -s <(ranges "$TMP/r/report.html") <(ranges "$TMP/rev/report.html") \
  || fail "the ranges differ when state.csv's columns are reordered"

# bad input: the message names the file and what is missing
expect_error() {
  local want=$1 dir=$2
  "$HEXSIM" report "$dir" > /dev/null 2> "$TMP/err"; local rc=$?
  [ "$rc" -eq 1 ] || fail "report of $dir exited $rc, expected 1"
  grep -qF -- "$want" "$TMP/err" || { fail "report of $dir did not say: $want"; cat "$TMP/err" >&2; }
}
files=("$TMP/r/"*.csv "$TMP/r/summary.json" "$TMP/r/scenario.yaml")
mkdir -p "$TMP/b1" "$TMP/b2" "$TMP/b3" "$TMP/b4"
cp "${files[@]}" "$TMP/b1/"; rm "$TMP/b1/arm.csv"
expect_error "$TMP/b1/arm.csv: cannot read" "$TMP/b1"
cp "${files[@]}" "$TMP/b2/"; sed -i '1s/,pitch\[rad\],/,pitch_rate[rad],/' "$TMP/b2/state.csv"
expect_error "$TMP/b2/state.csv: no column 'pitch[rad]' in the header" "$TMP/b2"
cp "${files[@]}" "$TMP/b3/"; sed -i '1s/,roll\[rad\],/,roll[deg],/' "$TMP/b3/state.csv"
expect_error "$TMP/b3/state.csv: column 'roll[deg]' is in another unit than 'roll[rad]'" "$TMP/b3"
cp "${files[@]}" "$TMP/b4/"; sed -i 's/"roll"/"rolls"/' "$TMP/b4/summary.json"
expect_error "$TMP/b4/summary.json:$(grep -n '"metrics"' "$TMP/b4/summary.json" | cut -d: -f1): metrics.roll: missing key" "$TMP/b4"
expect_error "$TMP/none/summary.json: cannot read" "$TMP/none"
"$HEXSIM" report --help | grep -q "usage: hexsim report DIR" || fail "hexsim report --help printed no usage"

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
