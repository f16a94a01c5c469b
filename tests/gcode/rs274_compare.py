"""Development aid, not a test: compare our canonical moves with LinuxCNC's `rs274 -g` on the corpus.

Needs linuxcnc-uspace (apt) for rs274. Usage: python tests/gcode/rs274_compare.py [profile]. Prints files whose
moves differ (end points, centres, direction and turns within 2e-4 in / 5e-3 mm) and the totals.
"""
import sys, subprocess, re
from pathlib import Path
from console.profile import load_profile
from console.gcode import decode_file
C = Path('/work/shared/corpus/linuxcnc')
p = load_profile(sys.argv[1] if len(sys.argv) > 1 else 'lc30a')
mm_machine = p.units == 'mm'
files = sorted(C.glob('nc_files/**/*.ngc')) + sorted(C.glob('tests/trajectory-planner/**/*.ngc')) + sorted(C.glob('tests/interp/good/*.ngc'))
num = r'(-?\d+\.\d+)'
AX = {'XY': (0,1,2), 'XZ': (2,0,1), 'YZ': (1,2,0)}
nfiles = 0; nbad = 0
for f in files:
    prog = decode_file(f, p, 'ngc')
    if prog.errors: continue
    out = subprocess.run(['rs274','-g',str(f)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60).stdout
    units_mm = True; plane = 'XY'; ref = []
    for l in out.split('\n'):
        if 'USE_LENGTH_UNITS' in l: units_mm = 'MM' in l
        m = re.search(r'SELECT_PLANE\(CANON_PLANE_(\w\w)\)', l)
        if m: plane = m.group(1)
        if 'STRAIGHT_TRAVERSE(' in l or 'STRAIGHT_FEED(' in l or 'ARC_FEED(' in l:
            vals = [float(v) for v in re.findall(r'-?\d+\.\d+|-?\d+', l.split('(',1)[1])]
            sc = (1.0 if units_mm else 25.4) if mm_machine else (1/25.4 if units_mm else 1.0)
            if 'ARC' in l:
                i1, i2, n = AX[plane]
                e = [0,0,0]; e[i1] = vals[0]*sc; e[i2] = vals[1]*sc; e[n] = vals[5]*sc
                c = (vals[2]*sc, vals[3]*sc); rot = int(vals[4])
                ref.append(('A', e, c, rot))
            else:
                ref.append(('L', [v*sc for v in vals[:3]], None, 0))
    ours = []
    for r in prog.blocks:
        if r['kind'] in (0,1): ours.append(('L', list(r['end']), None, 0))
        elif r['kind'] == 2:
            i1, i2, n = {17:(0,1,2),18:(2,0,1),19:(1,2,0)}[int(r['plane'])]
            ours.append(('A', list(r['end']), (r['center'][i1], r['center'][i2]), int(r['direction'])*int(r['turns'])))
    def dedup(seq):
        res = []; prev = [0,0,0]
        for k, e, c, rot in seq:
            if k == 'L' and max(abs(a-b) for a, b in zip(e, prev)) < 1e-6: continue
            res.append((k, e, c, rot)); prev = e
        return res
    ref, ours = dedup(ref), dedup(ours)
    nfiles += 1
    tol = 2e-4 if not mm_machine else 5e-3
    bad = None
    if len(ref) != len(ours): bad = f'count {len(ref)} vs {len(ours)}'
    else:
        for i, (a, b) in enumerate(zip(ref, ours)):
            if a[0] != b[0] or max(abs(x-y) for x, y in zip(a[1], b[1])) > tol or (a[2] and max(abs(x-y) for x,y in zip(a[2], b[2])) > tol) or a[3] != b[3]:
                bad = f'move {i}: ref {a} ours {b}'; break
    if bad:
        nbad += 1; print('DIFF', f.relative_to(C), bad)
print('compared', nfiles, 'different', nbad)
