#!/usr/bin/env python3
"""Markdown tables of docs/RESULTS.md's Navigation section from the sweeps' output folders.

Usage: scripts/nav_tables.py OUT_ROOT [TABLE...]
OUT_ROOT holds one folder per sweep, named as the sweep (`mite sweep FILE --out OUT_ROOT/NAME`):
nav_static_noise, nav_static_noise_redetect, nav_dynamic_noise, nav_detectors, nav_dt_range,
nav_slipd_static_noise, nav_easy_static_noise, nav_hard_static_noise, nav_easy_dynamic_noise,
nav_hard_dynamic_noise, and for the LK window comparison nav_lk_window, nav_easy_lk_window,
nav_hard_lk_window. TABLE names one of the functions below (default: all). Means and
standard errors come from each sweep's summary.json; "same run" counts compare the trace hashes
of results.jsonl seed by seed; step directions are read from the runs' trajectory_*_vo.csv.
VO energy per frame is the task's on-board energy / 121 frames.
"""
import csv, glob, json, math, os, sys

ROOT = None
FRAMES = 121
SIGMA = '/robots/0/camera/noise/gaussian_sigma'
DET = '/robots/0/tasks/0/detector'
WALK = '/robots/0/camera/noise/random_walk'
WINDOW = '/robots/0/tasks/0/klt/window'
DTR = '/robots/0/tasks/0/dynamic_threshold'
N = '/robots/0/navigation/0/'
E, MSE, ATE, KITTI = N + 'errors/mean_euclidean_m', N + 'errors/mse_m2', N + 'ate/rmse_m', N + 'relative/translation_percent'
TRK, CMP, DMAC = N + 'mean_tracked', N + 'work_per_frame/detector_comparisons', N + 'work_per_frame/detector_macs'
EN = '/robots/0/tasks/0/energy_j/onboard'


def key(overrides, *drop):
    return json.dumps({k: v for k, v in overrides.items() if k not in drop}, sort_keys=True)


class Sweep:
    def __init__(self, name):
        self.name = name
        self.dir = os.path.join(ROOT, name)
        s = json.load(open(os.path.join(self.dir, 'summary.json')))
        self.cells = {key(c['overrides']): c for c in s['cells']}
        self.runs = [json.loads(l) for l in open(os.path.join(self.dir, 'results.jsonl'))]

    def cell(self, **o):
        return self.cells[key(translate(o))]

    def m(self, metric, **o):
        return self.cell(**o)['metrics'][metric]['mean']

    def se(self, metric, **o):
        return self.cell(**o)['metrics'][metric]['stderr']

    def hashes(self, **o):
        k = key(translate(o))
        return {r['seed']: r['trace_hash'] for r in self.runs if key(r['overrides']) == k}

    def run_dirs(self, **o):
        k = key(translate(o))
        return {r['seed']: os.path.join(self.dir, 'runs', r['run']) for r in self.runs if key(r['overrides']) == k}

    def nav(self, **o):
        """The navigation block of each run's report.json, by seed."""
        out = {}
        for seed, d in self.run_dirs(**o).items():
            out[seed] = json.load(open(os.path.join(d, 'report.json')))['robots'][0]['navigation'][0]
        return out


def translate(o):
    t = {}
    for k, v in o.items():
        t[{'sigma': SIGMA, 'det': DET, 'walk': WALK, 'dtr': DTR,
           'min_tracked': '/robots/0/tasks/0/min_tracked'}[k]] = v
    return t


_cache = {}


def sw(name):
    if name not in _cache:
        _cache[name] = Sweep(name)
    return _cache[name]


def pm(s, metric, **o):
    return f'{s.m(metric, **o):.3f} ± {s.se(metric, **o):.3f}'


def uj(s, **o):
    return s.m(EN, **o) / FRAMES * 1e6


def same(s, a, b):
    ha, hb = s.hashes(**a), s.hashes(**b)
    return sum(1 for k in ha if hb.get(k) == ha[k]), len(ha)


def sep(n):
    return '|' + '---|' * n


def row(cells):
    return '| ' + ' | '.join(str(c) for c in cells) + ' |'


SIGMAS = list(range(0, 65, 5))


def fast_dt_table(name, sigmas=SIGMAS, extra=None, same_col=False):
    s = sw(name)
    head = ['sigma', 'FAST mean Euclidean (m)', 'FAST+DT mean Euclidean (m)', 'ratio FAST/DT (Euclidean)',
            'FAST MSE (m^2)', 'FAST+DT MSE (m^2)', 'ratio FAST/DT (MSE)', 'ATE FAST / DT (m)', 'tracked FAST / DT',
            'detector comparisons per frame FAST / DT', 'VO energy per frame FAST / DT (uJ)']
    if same_col:
        head.append('seeds where FAST and DT are the same run')
    lines = [row(head), sep(len(head))]
    for g in sigmas:
        f = dict(sigma=g, det='fast', **(extra or {}))
        d = dict(sigma=g, det='fast_dt', **(extra or {}))
        c = [g, pm(s, E, **f), pm(s, E, **d), f'{s.m(E, **f) / s.m(E, **d):.2f}', pm(s, MSE, **f), pm(s, MSE, **d),
             f'{s.m(MSE, **f) / s.m(MSE, **d):.2f}', f'{s.m(ATE, **f):.3f} / {s.m(ATE, **d):.3f}',
             f'{s.m(TRK, **f):.0f} / {s.m(TRK, **d):.0f}', f'{s.m(CMP, **f):.0f} / {s.m(CMP, **d):.0f}',
             f'{uj(s, **f):.2f} / {uj(s, **d):.2f}']
        if same_col:
            n, t = same(s, f, d)
            c.append(f'{n} of {t}')
        lines.append(row(c))
    return '\n'.join(lines)


def medium_static():
    return fast_dt_table('nav_static_noise', same_col=True)


def medium_redetect():
    return fast_dt_table('nav_static_noise_redetect', sigmas=range(0, 70, 10), extra={'min_tracked': 1000000}, same_col=True)


WALKS = [({'limit': 15}, 0), ({'limit': 30}, 0), ({'limit': 45}, 0),
         ({'limit': 15, 'initial_sigma': 15}, 15), ({'limit': 30, 'initial_sigma': 30}, 30),
         ({'limit': 45, 'initial_sigma': 45}, 45)]


def dynamic_table(name):
    s = sw(name)
    head = ['L', 'walk starts at', 'FAST mean Euclidean (m)', 'FAST+DT mean Euclidean (m)', 'ratio FAST/DT (Euclidean)',
            'FAST MSE (m^2)', 'FAST+DT MSE (m^2)', 'ratio FAST/DT (MSE)', 'ATE FAST / DT (m)', 'tracked FAST / DT',
            'VO energy per frame FAST / DT (uJ)', 'seeds where FAST and DT are the same run']
    lines = [row(head), sep(len(head))]
    for w, start in WALKS:
        f, d = dict(walk=w, det='fast'), dict(walk=w, det='fast_dt')
        n, t = same(s, f, d)
        lines.append(row([w['limit'], start, pm(s, E, **f), pm(s, E, **d), f'{s.m(E, **f) / s.m(E, **d):.2f}',
                          pm(s, MSE, **f), pm(s, MSE, **d), f'{s.m(MSE, **f) / s.m(MSE, **d):.2f}',
                          f'{s.m(ATE, **f):.3f} / {s.m(ATE, **d):.3f}', f'{s.m(TRK, **f):.0f} / {s.m(TRK, **d):.0f}',
                          f'{uj(s, **f):.2f} / {uj(s, **d):.2f}', f'{n} of {t}']))
    return '\n'.join(lines)


def medium_dynamic():
    return dynamic_table('nav_dynamic_noise')


def easy_dynamic():
    return dynamic_table('nav_easy_dynamic_noise')


def hard_dynamic():
    return dynamic_table('nav_hard_dynamic_noise')


def walk_same_across_L(name):
    """Seeds whose walk-from-0 runs have the same trace hash for L = 15, 30 and 45, per detector."""
    s = sw(name)
    out = []
    for det in ('fast', 'fast_dt'):
        h = [s.hashes(walk=w, det=det) for w, _ in WALKS[:3]]
        out.append(f'{det}: {sum(1 for k in h[0] if h[0][k] == h[1].get(k) == h[2].get(k))} of {len(h[0])}')
    return ', '.join(out)


def slipd_table(fd, fd_overrides, sl, sl_overrides, sigmas, ratio=True):
    """FAST and FAST+DT from sweep fd, SLIPD+DT from sweep sl."""
    a, b = sw(fd), sw(sl)
    head = ['sigma', 'FAST mean Euclidean (m)', 'FAST+DT', 'SLIPD+DT']
    if ratio:
        head += ['ratio SLIPD+DT / FAST+DT (Euclidean)', 'SLIPD+DT MSE (m^2)']
    head += ['ATE FAST / FAST+DT / SLIPD (m)', 'tracked FAST / DT / SLIPD', 'detector MACs per frame (SLIPD)',
             'detector comparisons per frame FAST / DT / SLIPD', 'VO energy per frame FAST / DT / SLIPD (uJ)']
    lines = [row(head), sep(len(head))]
    for g in sigmas:
        f, d, p = dict(sigma=g, det='fast'), dict(sigma=g, det='fast_dt'), dict(sigma=g, det='slipd')
        c = [g, pm(a, E, **f), pm(a, E, **d), pm(b, E, **p)]
        if ratio:
            c += [f'{b.m(E, **p) / a.m(E, **d):.2f}', pm(b, MSE, **p)]
        c += [f'{a.m(ATE, **f):.3f} / {a.m(ATE, **d):.3f} / {b.m(ATE, **p):.3f}',
              f'{a.m(TRK, **f):.0f} / {a.m(TRK, **d):.0f} / {b.m(TRK, **p):.0f}', f'{b.m(DMAC, **p):.0f}',
              f'{a.m(CMP, **f):.0f} / {a.m(CMP, **d):.0f} / {b.m(CMP, **p):.0f}',
              f'{uj(a, **f):.2f} / {uj(a, **d):.2f} / {uj(b, **p):.2f}']
        lines.append(row(c))
    return '\n'.join(lines)


def medium_detectors():
    return slipd_table('nav_detectors', None, 'nav_detectors', None, [0, 10, 20, 40, 60], ratio=False)


def medium_slipd_every_sigma():
    return slipd_table('nav_static_noise', None, 'nav_slipd_static_noise', None, SIGMAS)


def easy_static():
    return fast_dt_table('nav_easy_static_noise', same_col=True)


def easy_slipd():
    return slipd_table('nav_easy_static_noise', None, 'nav_easy_static_noise', None, SIGMAS)


def hard_static():
    return fast_dt_table('nav_hard_static_noise', same_col=True)


def hard_slipd():
    return slipd_table('nav_hard_static_noise', None, 'nav_hard_static_noise', None, SIGMAS)


RANGES = [(35, 70), (75, 150), (150, 300), (300, 600)]


def dt_range():
    s = sw('nav_dt_range')
    head = ['count range', 'sigma 0', 'sigma 20', 'sigma 40', 'sigma 60', 'mean over sigma', 'tracked (sigma 0 / 60)',
            'VO energy per frame, sigma 0 / 60 (uJ)']
    lines = [row(head), sep(len(head))]
    for lo, hi in RANGES:
        r = {'count_lo': lo, 'count_hi': hi}
        o = [dict(sigma=g, dtr=r) for g in (0, 20, 40, 60)]
        lines.append(row([f'{lo}-{hi}'] + [pm(s, E, **x) for x in o] +
                         [f'{sum(s.m(E, **x) for x in o) / 4:.3f}', f'{s.m(TRK, **o[0]):.0f} / {s.m(TRK, **o[3]):.0f}',
                          f'{uj(s, **o[0]):.2f} / {uj(s, **o[3]):.2f}']))
    return '\n'.join(lines)


TRAJ = [('easy', 'nav_easy_static_noise', 'nav_easy_static_noise', 'nav_easy_dynamic_noise'),
        ('medium', 'nav_static_noise', 'nav_slipd_static_noise', 'nav_dynamic_noise'),
        ('hard', 'nav_hard_static_noise', 'nav_hard_static_noise', 'nav_hard_dynamic_noise')]


def summary():
    rows = {k: [] for k in ['lo', 'hi', 'dyn0', 'dynL', 'same', 'sl0', 'below', 'mean', 'kitti', 'redet']}
    for _, fd, sl, dy in TRAJ:
        a, b, c = sw(fd), sw(sl), sw(dy)
        r = {g: a.m(MSE, sigma=g, det='fast') / a.m(MSE, sigma=g, det='fast_dt') for g in SIGMAS}
        lo = [r[g] for g in SIGMAS if g <= 20]
        hi = [r[g] for g in SIGMAS if g > 20]
        rows['lo'].append(f'{sum(lo) / len(lo):.2f}')
        rows['hi'].append(f'{sum(hi) / len(hi):.2f} ({min(hi):.2f}, {max(hi):.2f})')
        dr = lambda w: c.m(MSE, walk=w, det='fast') / c.m(MSE, walk=w, det='fast_dt')
        rows['dyn0'].append(f'{dr(WALKS[1][0]):.2f}, {dr(WALKS[2][0]):.2f}')
        rows['dynL'].append(f'{dr(WALKS[4][0]):.2f}, {dr(WALKS[5][0]):.2f}')
        ss = [same(a, dict(sigma=g, det='fast'), dict(sigma=g, det='fast_dt'))[0] for g in (40, 45, 50, 55, 60)]
        rows['same'].append(f'{min(ss)}-{max(ss)} of 10' if min(ss) != max(ss) else f'{min(ss)} of 10')
        rows['sl0'].append(f'{b.m(E, sigma=0, det="slipd") / a.m(E, sigma=0, det="fast_dt"):.2f}')
        below = [g for g in SIGMAS if b.m(E, sigma=g, det='slipd') < a.m(E, sigma=g, det='fast_dt')]
        rows['below'].append(f'{len(below)} ({", ".join(map(str, below))})')
        mean = lambda s, det: sum(s.m(E, sigma=g, det=det) for g in SIGMAS) / len(SIGMAS)
        rows['mean'].append(f'{mean(a, "fast"):.3f} / {mean(a, "fast_dt"):.3f} / {mean(b, "slipd"):.3f}')
        rows['kitti'].append(' / '.join(f'{a.m(KITTI, sigma=g, det="fast_dt"):.0f}' for g in (0, 20, 60)) + ' %')
    labels = {
        'lo': 'FAST/DT MSE ratio, mean over sigma 0-20',
        'hi': 'FAST/DT MSE ratio, mean over sigma 25-60 (lowest, highest)',
        'dyn0': 'FAST/DT MSE ratio, dynamic walk from 0, L = 30 and 45',
        'dynL': 'FAST/DT MSE ratio, dynamic walk from L, L = 30 and 45',
        'same': 'seeds where FAST and FAST+DT are the very same run, sigma 40-60',
        'sl0': 'SLIPD+DT / FAST+DT mean Euclidean, sigma 0',
        'below': "sigmas (of 13) where SLIPD+DT's mean Euclidean is below FAST+DT's",
        'mean': 'mean Euclidean over the 13 sigmas, FAST / FAST+DT / SLIPD+DT (m)',
        'kitti': 'KITTI relative translation error, FAST+DT, sigma 0 / 20 / 60',
    }
    lines = [row(['', 'easy', 'medium', 'hard']), sep(4)]
    for k, label in labels.items():
        lines.append(row([label] + rows[k]))
    return '\n'.join(lines)


def redetections():
    """Mean detections per run (of 121 frames) by trajectory, detector and sigma."""
    out = []
    for t, fd, sl, _ in TRAJ:
        for det, s in (('fast', sw(fd)), ('fast_dt', sw(fd)), ('slipd', sw(sl))):
            v = []
            for g in SIGMAS:
                n = s.nav(sigma=g, det=det)
                v.append(sum(x['redetections'] for x in n.values()) / len(n))
            out.append(f'{t:6s} {det:8s} ' + ' '.join(f'{x:5.1f}' for x in v))
    return 'sigma           ' + ' '.join(f'{g:5d}' for g in SIGMAS) + '\n' + '\n'.join(out)


def read_traj(run_dir):
    path = glob.glob(os.path.join(run_dir, 'trajectory_*_vo.csv'))[0]
    rows = list(csv.DictReader(open(path)))
    t = [(float(r['time_s']), [float(r[f'truth_{a}_m']) for a in 'xyz'], [float(r[f'estimate_{a}_m']) for a in 'xyz'])
         for r in rows]
    return t


def angle(u, v):
    nu, nv = math.sqrt(sum(x * x for x in u)), math.sqrt(sum(x * x for x in v))
    if nu < 1e-12 or nv < 1e-12:
        return None
    c = sum(a * b for a, b in zip(u, v)) / nu / nv
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def step_directions(det='fast_dt', sigma=0):
    """Angle between each frame's estimated and true displacement (first camera frame, so heading
    drift accumulates), mean over the frames of each run, then over seeds: first second and after."""
    out = []
    for t, fd, sl, _ in TRAJ:
        s = sw(sl if det == 'slipd' else fd)
        first, after, frozen = [], [], []
        for seed, d in sorted(s.run_dirs(sigma=sigma, det=det).items()):
            tr = read_traj(d)
            a1, a2, fz = [], [], 0
            for i in range(1, len(tr)):
                dt = [b - a for a, b in zip(tr[i - 1][1], tr[i][1])]
                de = [b - a for a, b in zip(tr[i - 1][2], tr[i][2])]
                ang = angle(de, dt)
                if ang is None:
                    fz += 1
                    continue
                (a1 if tr[i][0] <= 1.0 + 1e-9 else a2).append(ang)
            first.append(sum(a1) / len(a1))
            after.append(sum(a2) / len(a2))
            frozen.append(fz)
        out.append(f'{t:6s} {det} sigma {sigma}: first second {sum(first) / len(first):5.1f} deg, after {sum(after) / len(after):5.1f} deg '
                   f'(per seed after: {" ".join(f"{x:.0f}" for x in after)}); frames without a step {sum(frozen) / len(frozen):.1f}')
    return '\n'.join(out)


def steps():
    return '\n'.join(step_directions(det, g) for det in ('fast', 'fast_dt', 'slipd') for g in (0, 20, 60))


def difference_in_se(sweep_of, first, second):
    """Mean Euclidean of detector `second` minus `first`, in standard errors of the difference,
    per sigma and trajectory; sweep_of(trajectory row) names each detector's sweep."""
    out = []
    for row in TRAJ:
        a, b = sw(sweep_of(row, first)), sw(sweep_of(row, second))
        v = []
        for g in SIGMAS:
            d = b.m(E, sigma=g, det=second) - a.m(E, sigma=g, det=first)
            se = math.hypot(b.se(E, sigma=g, det=second), a.se(E, sigma=g, det=first))
            v.append(f'{d / se:+.1f}')
        out.append(f'{row[0]:6s} ' + ' '.join(f'{x:>5s}' for x in v))
    return 'sigma  ' + ' '.join(f'{g:5d}' for g in SIGMAS) + '\n' + '\n'.join(out)


def diff_se():
    """SLIPD+DT minus FAST+DT mean Euclidean in standard errors of the difference, per sigma."""
    return difference_in_se(lambda row, det: row[2] if det == 'slipd' else row[1], 'fast_dt', 'slipd')


def fast_vs_dt_se():
    """FAST minus FAST+DT mean Euclidean in standard errors of the difference, per sigma."""
    return difference_in_se(lambda row, det: row[1], 'fast_dt', 'fast')


LK_SWEEPS = [('easy', 'nav_easy_lk_window'), ('medium', 'nav_lk_window'), ('hard', 'nav_hard_lk_window')]
DETECTORS = [('fast', 'FAST'), ('fast_dt', 'FAST+DT'), ('slipd', 'SLIPD+DT')]
LK_WINDOWS = (16, 24)  # each against OpenCV's 21


def lk_runs(name):
    """Mean Euclidean error by (window, sigma, detector, seed), from a sweep's results.jsonl."""
    out = {}
    for line in open(os.path.join(ROOT, name, 'results.jsonl')):
        r = json.loads(line)
        o = r['overrides']
        out[(o[WINDOW], o[SIGMA], o[DET], r['seed'])] = r['metrics'][E]
    return out


def paired(runs, sigma, det, window):
    """Mean of window 21's errors, of `window`'s, and their seed-by-seed difference in standard errors."""
    seeds = sorted(s for (w, g, d, s) in runs if (w, g, d) == (21, sigma, det))
    old = [runs[(21, sigma, det, s)] for s in seeds]
    new = [runs[(window, sigma, det, s)] for s in seeds]
    diff = [b - a for a, b in zip(old, new)]
    mean = sum(diff) / len(diff)
    se = math.sqrt(sum((x - mean) ** 2 for x in diff) / (len(diff) - 1) / len(diff))
    return sum(old) / len(old), sum(new) / len(new), (mean / se if se > 0 else 0.0)


def lk_window():
    """Mean Euclidean error with LK windows 21 (OpenCV's), 16 and 24 per trajectory, detector and
    sigma, each of 16 and 24 with its difference from 21 in standard errors of the seed-by-seed
    (paired) difference; then, per detector and window, the cells where it is lower or higher
    than 21 by more than two of them."""
    out = []
    tally = {}
    for trajectory, name in LK_SWEEPS:
        runs = lk_runs(name)
        head = ['sigma'] + [f'{label}: 21 / 16 (s.e.) / 24 (s.e.)' for _, label in DETECTORS]
        out += [f'{trajectory}:', '', row(head), sep(len(head))]
        for g in SIGMAS:
            c = [g]
            for det, _ in DETECTORS:
                parts = []
                for w in LK_WINDOWS:
                    old, new, z = paired(runs, g, det, w)
                    t = tally.setdefault((det, w), [0, 0, 0])
                    t[0] += z < -2
                    t[1] += z > 2
                    t[2] += 1
                    parts.append(f'{new:.3f} ({z:+.1f})')
                c.append(f'{old:.3f} / ' + ' / '.join(parts))
            out.append(row(c))
        out.append('')
    head = ['detector', 'window', 'cells lower than 21 by > 2 s.e.', 'cells higher by > 2 s.e.', 'cells']
    out += [row(head), sep(len(head))]
    for det, label in DETECTORS:
        for w in LK_WINDOWS:
            lower, higher, n = tally[(det, w)]
            out.append(row([label, w, lower, higher, n]))
    return '\n'.join(out)


ALL = ['summary', 'medium_static', 'medium_redetect', 'medium_dynamic', 'medium_detectors', 'medium_slipd_every_sigma',
       'dt_range', 'easy_static', 'easy_slipd', 'easy_dynamic', 'hard_static', 'hard_slipd', 'hard_dynamic',
       'redetections', 'steps', 'diff_se', 'fast_vs_dt_se', 'lk_window']

if __name__ == '__main__':
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    ROOT = sys.argv[1]
    for name in sys.argv[2:] or ALL:
        print(f'## {name}\n')
        try:
            print(globals()[name]())
        except FileNotFoundError as e:
            print(f'(missing: {e.filename})')
        print()
