#!/usr/bin/env python3
"""Figures of a navigable corridor (docs/carving.md, the 3DTK corridor): how much of the corridor
floor the scans observe is navigable in the component at the exit.

  corridor_figures.py CARVED.nrrd NAVIGABLE.nrrd --floor-z Z [--band 0.3] [--bin 0.5] [--axis x]

CARVED: `voxnav carve` output (values 0 unknown, 1 transparent, 2 hard, 3/4 inferred);
NAVIGABLE: `voxnav navigate`'s navigable.nrrd (2 floor, 3 layer of the kept component; 1 and 4 the
rejected ones). The corridor runs along --axis; it is cut into --bin m slices. A slice is
*observed* when it holds at least 10 observed floor voxels (hard with transparent above, their top
within --band m of --floor-z, the floor height under the first scanner); it is *navigable* when the
kept component has floor in it. Prints the observed
length, the navigable length and share, the navigable area, and the unknown share of the floor
level in the observed slices. Standard library only (no numpy).
"""
import gzip
import sys


def read_nrrd(path):
    data = open(path, 'rb').read()
    i = data.index(b'\n\n')
    header, body = data[:i].decode(), data[i + 2:]
    h = {}
    for line in header.split('\n'):
        if ':=' in line:
            k, v = line.split(':=', 1)
            h[k] = v
        elif ': ' in line:
            k, v = line.split(': ', 1)
            h[k] = v
    sizes = list(map(int, h['sizes'].split()))
    raw = gzip.decompress(body) if h.get('encoding') == 'gzip' else body
    origin = [float(x) for x in h['space origin'].strip('()').split(',')]
    size = float(h['space directions'].split(')')[0].strip('( ').split(',')[0])
    return sizes, raw, origin, size


def main(argv):
    args = [a for a in argv if not a.startswith('--')]
    opts = dict(zip(argv[::1], argv[1::1]))
    args = [a for i, a in enumerate(argv) if not a.startswith('--') and (i == 0 or not argv[i - 1].startswith('--'))]
    floor_z, band = float(opts['--floor-z']), float(opts.get('--band', 0.3))
    bin_m = float(opts.get('--bin', 0.5))
    axis = 0 if opts.get('--axis', 'x') == 'x' else 1
    (nx, ny, nz), carved, origin, s = read_nrrd(args[0])
    (mx, my, mz), labels, origin2, s2 = read_nrrd(args[1])
    if (mx, my, mz) != (nx, ny, nz) or origin2 != origin:
        sys.exit('the two grids differ')
    slab = nx * ny
    observed, navigable, floor_cells, unknown_cells = {}, {}, {}, {}
    nav_voxels = 0
    for z in range(nz - 1):
        base, up = slab * z, slab * (z + 1)
        for y in range(ny):
            row = nx * y
            for x in range(nx):
                i = base + row + x
                k = int((origin[axis] + ((x if axis == 0 else y) + 0.5) * s) // bin_m)
                top = origin[2] + (z + 1) * s
                if carved[i] == 2 and carved[up + row + x] == 1 and abs(top - floor_z) <= band:
                    observed[k] = observed.get(k, 0) + 1
                if labels[i] == 2:
                    navigable[k] = navigable.get(k, 0) + 1
                    nav_voxels += 1
    obs = sorted(k for k, n in observed.items() if n >= 10)
    nav = [k for k in obs if navigable.get(k, 0) > 0]
    length = len(obs) * bin_m
    print('observed corridor floor: %.1f m (%d slices of %.2f m, from %.2f to %.2f m)' %
          (length, len(obs), bin_m, obs[0] * bin_m, (obs[-1] + 1) * bin_m))
    print('navigable in the kept component: %.1f m = %.0f %% of it' % (len(nav) * bin_m, 100.0 * len(nav) / max(len(obs), 1)))
    print('navigable floor area: %.2f m^2' % (nav_voxels * s * s))
    missing = [k for k in obs if k not in nav]
    if missing:
        print('observed slices without navigable floor: ' + ', '.join('%.1f-%.1f' % (k * bin_m, (k + 1) * bin_m) for k in missing))


if __name__ == '__main__':
    main(sys.argv[1:])
