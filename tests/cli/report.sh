#!/usr/bin/env bash
# `hexsim report`: a short real run (the services over DDS, loopback-only configuration), then
# its report. Every plot must be there as a valid PNG (signature, chunk CRCs, image data that
# decodes to the size in its header, and coloured data lines on the page) and a valid SVG (it
# parses, and holds paths, one of them long: a data line); report.html must link every plot
# with relative links only, and nothing external. Columns are found by name: a folder whose
# state.csv has its columns in reverse order gives the same ranges. Bad input: the message
# names the file and what is missing, and the exit status is 1.
set -u
: "${HEXSIM:?HEXSIM must name the hexsim binary}"
cd "$(dirname "$0")/../.."
export CYCLONEDDS_URI="file://$(pwd)/config/cyclonedds-loopback.xml"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/hexsim-report.XXXXXX"); trap 'rm -rf "$TMP"' EXIT
FAILED=0
fail() { echo "FAIL: $*" >&2; FAILED=1; }
PLOTS="altitude attitude drift control rotors joints cg inertia disturbance"

"$HEXSIM" run scenarios/hover-arm.yaml --set run.duration=2 --out "$TMP/r" --quiet > "$TMP/run.out" 2>&1 \
  || { cat "$TMP/run.out" >&2; fail "hexsim run failed"; exit 1; }
"$HEXSIM" report "$TMP/r" > "$TMP/report.out" 2> "$TMP/report.err" || { cat "$TMP/report.err" >&2; fail "hexsim report failed"; }
grep -q "report: $TMP/r/report.html" "$TMP/report.out" || fail "hexsim report did not say where the report is"

python3 - "$TMP/r" $PLOTS <<'PY' || fail "the plots or report.html are not right"
import html.parser, os, struct, sys, zlib
import xml.etree.ElementTree as ET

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
    if len(raw) != h * (stride + 1):
        raise ValueError('image data has %d bytes, expected %d' % (len(raw), h * (stride + 1)))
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

def check_png(path):
    size = os.path.getsize(path)
    w, h, bpp, rows = png_rows(open(path, 'rb').read())
    coloured = 0
    for r in rows:
        for i in range(0, len(r) - bpp + 1, bpp):
            px = r[i:i + 3] if bpp >= 3 else r[i:i + 1] * 3
            coloured += max(px) - min(px) > 80
    frac = coloured / float(w * h)
    if w < 600 or h < 300 or size < 8000 or frac < 0.002:
        raise ValueError('%dx%d, %d bytes, %.2f %% coloured pixels: no plot in it' % (w, h, size, 100 * frac))
    return '%dx%d, %.1f %% coloured' % (w, h, 100 * frac)

def check_svg(path):
    root = ET.parse(path).getroot()
    if root.tag != '{http://www.w3.org/2000/svg}svg':
        raise ValueError('root element is %s' % root.tag)
    paths = [p.get('d', '') for p in root.iter('{http://www.w3.org/2000/svg}path')]
    longest = max((len(d) for d in paths), default=0)
    if len(paths) < 5 or longest < 500:
        raise ValueError('%d paths, longest %d characters: no data line' % (len(paths), longest))
    return '%d paths' % len(paths)

class Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links = []
    def handle_starttag(self, tag, attrs):
        self.links += [v for k, v in attrs if k in ('src', 'href') and v]

d, plots, bad = sys.argv[1], sys.argv[2:], []
for name in plots:
    for ext, check in (('png', check_png), ('svg', check_svg)):
        path = os.path.join(d, 'plots', name + '.' + ext)
        try:
            print('%-24s %s' % (name + '.' + ext, check(path)))
        except Exception as e:
            bad.append('%s: %s' % (path, e))
page = open(os.path.join(d, 'report.html')).read()
p = Links()
p.feed(page)
for name in plots:
    for ext in ('png', 'svg'):
        if 'plots/%s.%s' % (name, ext) not in p.links:
            bad.append('report.html does not link plots/%s.%s' % (name, ext))
for link in p.links:
    if '://' in link or link.startswith('/') or link.startswith('//'):
        bad.append('report.html links outside the folder: %s' % link)
    elif not link.startswith('#') and not os.path.exists(os.path.join(d, link)):
        bad.append('report.html links a missing file: %s' % link)
for want in ('Step-response figures', 'steady-state error', 'Ranges over the run', 'hover-arm'):
    if want not in page:
        bad.append('report.html lacks "%s"' % want)
print('\n'.join(bad) if bad else 'every plot is a valid PNG and SVG, and report.html links them all')
sys.exit(1 if bad else 0)
PY

# columns by name, not position: state.csv with its columns reversed gives the same ranges
mkdir -p "$TMP/rev"
cp "$TMP/r/summary.json" "$TMP/r/arm.csv" "$TMP/r/command.csv" "$TMP/rev/"
awk -F, -v OFS=, '{ for (i = NF; i > 1; i--) printf "%s,", $i; print $1 }' "$TMP/r/state.csv" > "$TMP/rev/state.csv"
"$HEXSIM" report "$TMP/rev" --quiet > "$TMP/rev.out" 2>&1 || { cat "$TMP/rev.out" >&2; fail "report of the reversed state.csv failed"; }
[ -s "$TMP/rev.out" ] && fail "--quiet printed: $(cat "$TMP/rev.out")"
ranges() { sed -n '/Ranges over the run/,$p' "$1"; }
cmp -s <(ranges "$TMP/r/report.html") <(ranges "$TMP/rev/report.html") \
  || fail "the ranges differ when state.csv's columns are reordered"

# bad input: the message names the file and what is missing
expect_error() {
  local want=$1 dir=$2
  "$HEXSIM" report "$dir" > /dev/null 2> "$TMP/err"; local rc=$?
  [ "$rc" -eq 1 ] || fail "report of $dir exited $rc, expected 1"
  grep -qF -- "$want" "$TMP/err" || { fail "report of $dir did not say: $want"; cat "$TMP/err" >&2; }
}
mkdir -p "$TMP/b1" "$TMP/b2" "$TMP/b3" "$TMP/b4"
cp "$TMP/r/"*.csv "$TMP/r/summary.json" "$TMP/b1/"; rm "$TMP/b1/arm.csv"
expect_error "$TMP/b1/arm.csv: cannot read" "$TMP/b1"
cp "$TMP/r/"*.csv "$TMP/r/summary.json" "$TMP/b2/"; sed -i '1s/,pitch\[rad\],/,pitch_rate[rad],/' "$TMP/b2/state.csv"
expect_error "$TMP/b2/state.csv: no column 'pitch[rad]' in the header" "$TMP/b2"
cp "$TMP/r/"*.csv "$TMP/r/summary.json" "$TMP/b3/"; sed -i '1s/,roll\[rad\],/,roll[deg],/' "$TMP/b3/state.csv"
expect_error "$TMP/b3/state.csv: column 'roll[deg]' is in another unit than 'roll[rad]'" "$TMP/b3"
cp "$TMP/r/"*.csv "$TMP/r/summary.json" "$TMP/b4/"; sed -i 's/"roll"/"rolls"/' "$TMP/b4/summary.json"
expect_error "$TMP/b4/summary.json:$(grep -n '"metrics"' "$TMP/b4/summary.json" | cut -d: -f1): metrics.roll: missing key" "$TMP/b4"
expect_error "$TMP/none/summary.json: cannot read" "$TMP/none"
"$HEXSIM" report --help | grep -q "usage: hexsim report DIR" || fail "hexsim report --help printed no usage"

[ "$FAILED" -eq 0 ] && echo PASS
exit "$FAILED"
