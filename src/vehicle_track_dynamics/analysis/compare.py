"""`scripts/compare BAG_A BAG_B [...]`: overlay the channels of several runs (e.g. the
conventional, wlse and direct coupling, or two speeds) and tabulate their differences
from the first run, which is the reference."""
import argparse
import json
import os
import re
import sys

import numpy as np

from . import markdown as md
from .bag_reader import read_run
from .csv_export import columns_and_values
from .errors import AnalysisError
from .evaluate import analyse, format_number
from .report import add_evaluation_options, load_context, options_from_args

# Channel groups of the difference table: (title, column regex, unit, scale to the unit).
GROUPS = (
    ('Wheelset lateral y', r'^ws\d_y_m$', 'mm', 1e3),
    ('Wheelset vertical z', r'^ws\d_z_m$', 'mm', 1e3),
    ('Wheelset roll', r'^ws\d_roll_rad$', 'mrad', 1e3),
    ('Wheelset yaw', r'^ws\d_yaw_rad$', 'mrad', 1e3),
    ('Lateral force Q', r'^Q_\d[LR]_N$', 'kN', 1e-3),
    ('Vertical force P', r'^P_\d[LR]_N$', 'kN', 1e-3),
    ('Rail lateral displacement', r'^rail_y_\d[LR]_m$', 'mm', 1e3),
    ('Rail vertical displacement', r'^rail_z_\d[LR]_m$', 'mm', 1e3),
    ('Car-body lateral acceleration', r'^carbody_ay_mps2$', 'm/s^2', 1.0),
    ('Car-body vertical acceleration', r'^carbody_az_mps2$', 'm/s^2', 1.0),
    ('Force evaluations per step', r'^iterations$', '-', 1.0),
)
# Indices tabulated side by side.
INDEX_KEYS = ('qp', 'qp_filtered', 'unloading', 'h', 'wz_lateral_car_body_centre',
              'wz_vertical_car_body_centre', 'acc_max_lateral', 'acc_max_vertical',
              'evaluations_mean', 'real_time_factor')
# Overlaid channels: (column, axis label, scale).
OVERLAY = (('ws1_y_m', 'Wheelset 1 lateral y (mm)', 1e3),
           ('Q_1L_N', 'Q of wheel 1L (kN)', 1e-3),
           ('P_1L_N', 'P of wheel 1L (kN)', 1e-3),
           ('carbody_ay_mps2', 'Car-body lateral acc. (m/s$^2$)', 1.0),
           ('carbody_az_mps2', 'Car-body vertical acc. (m/s$^2$)', 1.0),
           ('iterations', 'Force evaluations per step (-)', 1.0))


class Series(object):
    def __init__(self, run, label):
        self.run = run
        self.label = label
        cols = columns_and_values(run)
        self.t = cols[0][2]
        self.columns = dict((name, np.asarray(v, dtype=float)) for name, _, v in cols[1:])


def differences(ref, other):
    """Per channel group: max |other - ref| on the reference's samples inside the common
    time range (other is interpolated linearly), with the column where it occurs."""
    lo, hi = max(ref.t[0], other.t[0]), min(ref.t[-1], other.t[-1])
    keep = (ref.t >= lo - 1e-9) & (ref.t <= hi + 1e-9)
    out = []
    for title, pattern, unit, scale in GROUPS:
        names = sorted(n for n in ref.columns if re.match(pattern, n) and n in other.columns)
        if not names or not np.any(keep):
            continue
        best = (-1.0, None, 0.0)
        ref_max = 0.0
        for n in names:
            a = ref.columns[n][keep]
            b = np.interp(ref.t[keep], other.t, other.columns[n])
            d = float(np.max(np.abs(b - a)))
            ref_max = max(ref_max, float(np.max(np.abs(a))))
            if d > best[0]:
                best = (d, n, float(np.max(np.abs(a))))
        out.append(dict(group=title, channel=best[1], unit=unit, max_diff=best[0] * scale,
                        ref_max=ref_max * scale,
                        relative=best[0] / ref_max if ref_max > 0 else float('nan')))
    return out, (lo, hi)


def overlay_figure(series, path, x_axis):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rows = [o for o in OVERLAY if all(o[0] in s.columns for s in series)]
    if not rows:
        return None
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, 2.1 * len(rows) + 0.8), sharex=True)
    axes = np.atleast_1d(axes)
    styles = ('-', '--', ':', '-.')
    for ax, (name, label, scale) in zip(axes, rows):
        for k, s in enumerate(series):
            x = s.columns['distance_m'] if x_axis == 'distance' and 'distance_m' in s.columns \
                else s.t
            drawstyle = 'steps-post' if name == 'iterations' else 'default'
            ax.plot(x, scale * s.columns[name], ls=styles[k % len(styles)], lw=1.1,
                    label=s.label, drawstyle=drawstyle)
        ax.set_ylabel(label, fontsize=9)
        ax.grid(alpha=0.35)
    axes[0].legend(loc='best', fontsize=8, ncol=min(len(series), 4))
    axes[-1].set_xlabel('Distance run s (m)' if x_axis == 'distance' else 'Time t (s)')
    axes[0].set_title('Comparison of %d runs (reference: %s)' % (len(series), series[0].label))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def compare(bags, labels=None, out_dir=None, options_factory=None, x_axis='distance'):
    """Compare runs; returns (markdown text, result dict). Writes files when out_dir."""
    if len(bags) < 2:
        raise AnalysisError('compare needs at least two bags')
    runs = [read_run(b) for b in bags]
    if labels is None:
        labels = []
        for r in runs:
            labels.append('%s (%s)' % (r.name, r.method) if r.method else r.name)
        if len(set(labels)) < len(labels):
            labels = ['%d: %s' % (i + 1, l) for i, l in enumerate(labels)]
    elif len(labels) != len(runs):
        raise AnalysisError('--labels has %d names for %d bags' % (len(labels), len(runs)))
    series = [Series(r, l) for r, l in zip(runs, labels)]
    analyses = []
    for r, b in zip(runs, bags):
        summary, scenario, _ = load_context(b, run=r)
        analyses.append(analyse(r, options_factory() if options_factory else None, summary,
                                scenario))

    parts = ['# Comparison of %d runs\n' % len(runs)]
    parts.append(md.table(['Run', 'Bag', 'Method', 'Speed (km/h)', 'Samples'],
                          [(s.label, '`%s`' % r.path, r.method or '-',
                            '%.1f' % (3.6 * r.speed_mps), len(s.t))
                           for s, r in zip(series, runs)], 'lllrr'))
    parts.append('## Indices\n')
    rows = []
    for key in INDEX_KEYS:
        found = []
        for a in analyses:
            try:
                found.append(a.result(key))
            except KeyError:
                found.append(None)
        first = next((f for f in found if f is not None), None)
        if first is None:
            continue
        rows.append(['%s (%s)' % (first.name, first.unit) if first.unit != '-' else first.name]
                    + [f.text if f is not None else 'n/a' for f in found])
    parts.append(md.table(['Index'] + labels, rows))
    result = dict(runs=[dict(label=l, bag=b) for l, b in zip(labels, bags)], differences=[])
    for s in series[1:]:
        diffs, (lo, hi) = differences(series[0], s)
        result['differences'].append(dict(label=s.label, reference=series[0].label,
                                          t_from_s=lo, t_to_s=hi, channels=diffs))
        parts.append('## %s minus %s\n' % (s.label, series[0].label))
        parts.append('Common time range %.4f-%.4f s; the other run is interpolated onto the '
                     'reference samples.\n' % (lo, hi))
        parts.append(md.table(
            ['Channel group', 'Largest at', 'max abs difference', 'max abs reference', 'Unit',
             'Relative (%)'],
            [(d['group'], d['channel'], '%.4g' % d['max_diff'], '%.4g' % d['ref_max'], d['unit'],
              format_number(100 * d['relative'], '%.3g')) for d in diffs], 'llrrlr'))
    if out_dir:
        try:
            os.makedirs(out_dir, exist_ok=True)
        except OSError as e:
            raise AnalysisError('cannot create %s (%s)' % (out_dir, e.strerror or e))
        fig = overlay_figure(series, os.path.join(out_dir, 'compare_channels.png'), x_axis)
        if fig:
            parts.append('## Channels\n\n![Overlaid channels](%s)\n' % os.path.basename(fig))
        text = '\n'.join(parts)
        with open(os.path.join(out_dir, 'compare.md'), 'w') as f:
            f.write(text)
        with open(os.path.join(out_dir, 'compare.html'), 'w') as f:
            f.write(md.to_html(text, 'Comparison of %d runs' % len(runs)))
        with open(os.path.join(out_dir, 'compare.json'), 'w') as f:
            json.dump(result, f, indent=1)
    return '\n'.join(parts), result


def main(argv):
    parser = argparse.ArgumentParser(
        prog='compare', description='Overlay the channels of several runs and tabulate their '
        'differences from the first (the reference).')
    parser.add_argument('bags', nargs='+', metavar='BAG', help='two or more bags')
    parser.add_argument('--labels', help='comma-separated run names (default: bag name and '
                        'coupling method)')
    parser.add_argument('--output', '-o', default='compare',
                        help='folder for compare.md/.html/.json and compare_channels.png '
                        '(default: %(default)s)')
    parser.add_argument('--x', choices=('distance', 'time'), default='distance',
                        help='abscissa of the overlay (default %(default)s)')
    add_evaluation_options(parser)
    args = parser.parse_args(argv)
    if len(args.bags) < 2:
        parser.error('give at least two bags')
    labels = [l.strip() for l in args.labels.split(',')] if args.labels else None
    options_from_args(args)  # validate once before reading
    text, _ = compare(args.bags, labels, args.output, lambda: options_from_args(args), args.x)
    sys.stdout.write(text)
    sys.stderr.write('compare: wrote %s\n' % os.path.join(args.output, 'compare.md'))
    return 0
