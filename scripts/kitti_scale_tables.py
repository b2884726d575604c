#!/usr/bin/env python3
"""Markdown tables of docs/RESULTS.md's "The paper's scale" sections from the sweeps' output folders.

Usage: scripts/kitti_scale_tables.py OUT_ROOT SEQUENCE
OUT_ROOT holds the rendered sequence (OUT_ROOT/kitti_scale_SEQUENCE, `mite run` of
scenarios/experiments/trajectories/kitti_scale_SEQUENCE.json) and the two sweeps' folders
(`mite sweep scenarios/experiments/kitti_scale[_SEQUENCE]_{static,dynamic}_noise.json`, default
--out); SEQUENCE is easy, medium or hard (medium's sweeps have no sequence in their name).
Means and standard errors are over each cell's seeds (sample standard deviation / sqrt(n)).

The last table splits each run's rotation error by stretch of the path: the sum over the
stretch's frames of the angle between the true and the estimated frame-to-frame rotation, read
from the run's results/00.txt and the sequence's poses/00.txt (the KITTI devkit's rotation
error, per frame rather than per length). A stretch is a run of frames turning by more than
1 degree a frame (a turn) or not (straight).
"""
import json, math, os, sys


def mean_stderr(values):
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, 0.0
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, sd / math.sqrt(n)


def g(x):
    return ('%.3g' % x) if abs(x) >= 1e-3 or x == 0 else ('%.2g' % x)


def pm(values):
    m, se = mean_stderr(values)
    return g(m) if se <= 1e-9 * abs(m) else '%s ± %s' % (g(m), g(se))


def load_poses(path):
    poses = []
    for line in open(path):
        v = list(map(float, line.split()))
        poses.append([v[r * 4:r * 4 + 3] for r in range(3)])
    return poses


def rotation_between(a, b):  # angle of a^T b, degrees
    trace = sum(a[k][i] * b[k][i] for i in range(3) for k in range(3))
    return math.degrees(math.acos(max(-1.0, min(1.0, (trace - 1.0) / 2.0))))


def relative(poses, i):  # rotation of frame i in frame i-1
    a, b = poses[i - 1], poses[i]
    return [[sum(a[k][r] * b[k][c] for k in range(3)) for c in range(3)] for r in range(3)]


def stretches(truth):
    """[(name, first frame, last frame)] of the steps 1..n-1, split where turning starts or stops."""
    turning = [rotation_between(truth[i - 1], truth[i]) > 1.0 for i in range(1, len(truth))]
    out, start, turns, straights = [], 0, 0, 0
    for i in range(1, len(turning) + 1):
        if i == len(turning) or turning[i] != turning[start]:
            if turning[start]:
                turns += 1
                out.append(('turn %d' % turns, start + 1, i))
            else:
                straights += 1
                out.append(('straight %d' % straights, start + 1, i))
            start = i
    return out


def runs(root, sweep):
    return [json.loads(line) for line in open(os.path.join(root, sweep, 'results.jsonl')) if json.loads(line)['status'] == 'ok']


def table(root, sweep, axis, label):
    cells = {}
    for r in runs(root, sweep):
        value = r['overrides'][axis]
        value = value['limit'] if isinstance(value, dict) else value
        cells.setdefault(value, {}).setdefault(r['overrides']['/visual_odometry/detector'], []).append(r)
    print('| %s | FAST MSE (m^2) | FAST+DT MSE (m^2) | FAST / FAST+DT | FAST ATE (m) | FAST+DT ATE (m) | tracked FAST / DT '
          '| re-detections FAST / DT | energy FAST / DT (J) |' % label)
    print('|---|---|---|---|---|---|---|---|---|')
    for value in sorted(cells):
        f, d = cells[value].get('fast', []), cells[value].get('fast_dt', [])
        if not f or not d:
            continue
        col = lambda rows, m: [r['metrics'][m] for r in rows]
        mean = lambda rows, m: mean_stderr(col(rows, m))[0]
        print('| %s | %s | %s | %.2fx | %s | %s | %d / %d | %.3g / %.3g | %.3f / %.3f |' % (
            value, pm(col(f, '/errors/mse_m2')), pm(col(d, '/errors/mse_m2')),
            mean(f, '/errors/mse_m2') / mean(d, '/errors/mse_m2'), pm(col(f, '/ate/rmse_m')), pm(col(d, '/ate/rmse_m')),
            round(mean(f, '/mean_tracked')), round(mean(d, '/mean_tracked')), mean(f, '/redetections'),
            mean(d, '/redetections'), mean(f, '/energy/total_j'), mean(d, '/energy/total_j')))
    print()


def rotation_table(root, sequence, sweeps):
    truth = load_poses(os.path.join(root, 'kitti_scale_' + sequence, 'kitti', 'rig', 'poses', '00.txt'))
    parts = stretches(truth)
    print('| noise | detector | ' + ' | '.join('%s (frames %d-%d)' % p for p in parts) + ' |')
    print('|---|---|' + '---|' * len(parts))
    for sweep, axis in sweeps:
        cells = {}
        for r in runs(root, sweep):
            estimate = load_poses(os.path.join(root, sweep, 'runs', r['run'], 'results', '00.txt'))
            per_frame = [rotation_between(relative(truth, i), relative(estimate, i)) for i in range(1, len(truth))]
            value = r['overrides'][axis]
            name = ('L %s' % value['limit']) if isinstance(value, dict) else ('sigma %s' % value)
            cells.setdefault((name, r['overrides']['/visual_odometry/detector']), []).append(
                [sum(per_frame[first - 1:last]) for _, first, last in parts])
        for (name, detector), rows in cells.items():
            print('| %s | %s | ' % (name, detector) + ' | '.join(pm([row[k] for row in rows]) for k in range(len(parts))) + ' |')
    print()


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in ('easy', 'medium', 'hard'):
        sys.exit(__doc__)
    root, sequence = sys.argv[1], sys.argv[2]
    prefix = 'kitti_scale' if sequence == 'medium' else 'kitti_scale_' + sequence
    static, dynamic = prefix + '_static_noise', prefix + '_dynamic_noise'
    table(root, static, '/noise/gaussian_sigma', 'sigma')
    table(root, dynamic, '/noise/random_walk', 'L')
    print('Rotation error (deg, summed over the stretch), mean ± standard error:\n')
    rotation_table(root, sequence, [(static, '/noise/gaussian_sigma'), (dynamic, '/noise/random_walk')])


if __name__ == '__main__':
    main()
