#!/usr/bin/python3
"""Potential of a disk made in NumPy, with the diskgrav module instead of files and the program: the
clumps disk (docs/analytic-disks.md) sampled on an n x n grid, Phi from diskgrav.potential(), and beside
it the error against the disk's exact potential. Writes a PNG (docs/python.md "Example").

Usage: PYTHONPATH=build/python python/examples/plot_potential.py [--n 256] [--output potential.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import diskgrav


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--n", type=int, default=256)
    p.add_argument("--output", default="potential.png")
    args = p.parse_args()

    disk = diskgrav.disks.make("clumps")
    h = 2 * disk.extent / args.n
    c = -disk.extent + (np.arange(args.n) + 0.5) * h  # cell centres
    x, y = np.meshgrid(c, c)
    phi = diskgrav.potential(disk.sigma(x, y), h, x0=-disk.extent, y0=-disk.extent, planner="estimate")
    error = np.abs(phi - disk.phi(x, y)) / np.max(np.abs(disk.phi(x, y)))

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2), constrained_layout=True)
    extent = [-disk.extent, disk.extent, -disk.extent, disk.extent]
    fig.colorbar(left.imshow(phi, origin="lower", extent=extent, cmap="viridis"), ax=left, label="Phi")
    left.set_title(f"clumps disk, lattice kernel, {args.n}$^2$")
    shown = right.imshow(np.log10(np.maximum(error, 1e-16)), origin="lower", extent=extent, cmap="magma")
    fig.colorbar(shown, ax=right, label="log10 relative error")
    right.set_title(f"error against the exact Phi (max {error.max():.1e})")
    for ax in (left, right):
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    fig.savefig(args.output, dpi=120)
    print(f"{args.output}: max relative error {error.max():.2e}")


if __name__ == "__main__":
    main()
