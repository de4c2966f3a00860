"""Kinetic-energy budget of a run from its snapshots: what viscosity, surface tension and the
fluid's compression account for, and the remainder that only the scheme can have taken.

For an isothermal (barotropic) flow in a periodic box the energy equation is

    d/dt (K + E_el + E_s) = -Phi_visc - D_num,

K = sum 1/2 m |u|^2 the kinetic energy, E_el = sum m e(rho) the elastic energy of the Tait
EOS (below), E_s = sigma * (interface length in 2D, area in 3D) the surface energy, Phi_visc the
physical viscous dissipation and D_num >= 0 (for a dissipative scheme) what the discretisation
removes. Between two snapshots t_a < t_b:

    numerical = -(dK + dE_el + dE_s) - integral of Phi_visc dt,

the viscous integral from the two snapshots' rates as the exact integral of the exponential
through them, (Phi_a - Phi_b) dt / ln(Phi_a / Phi_b) (the trapezoidal rule where either rate is
zero or they are within 1e-9 of each other). An interval whose end rates differ by more than
RATE_RESOLVED_RATIO is "unresolved": its rate changes on a time scale shorter than the snapshot
spacing (the KH jet's initial liquid shear layer relaxes in alpha^2 / nu_l ~ 15 us) and its
viscous integral is not to be trusted; the totals are given over all intervals and over the
resolved intervals alone. Everything is per metre of depth
in 2D (J/m).

Viscous dissipation rate Phi_visc = sum_i V_i 2 mu_i S_i : S_i, S = (grad u + grad u^T)/2 at
each particle from the linearly exact ("corrected") kernel gradient

    grad u_i = [sum_j V_j (u_j - u_i) (x) grad W_ij] . [sum_j V_j (x_j - x_i) (x) grad W_ij]^-1,

Wendland C4 with h = GRADIENT_HDX dx (exact for any linear velocity field), mu_i the dynamic
viscosity of particle i's phase, V_i = m_i / rho_i. 2 mu S:S is the Newtonian dissipation of an
incompressible fluid; the weakly compressible runs have |div u| / |grad u| of order the Mach
number, and the bulk part (which the deviatoric form would remove) is left in: the estimate
states it as `div_u_rms` beside the rate.

Elastic energy: with p = p0 + B [(rho/rho0)^gamma - 1], a parcel's work against p - p0 (p0
does no net work in a periodic box of fixed volume) is e(rho) = integral_rho0^rho (p - p0)/r^2 dr
        = B [ (rho^(gamma-1) - rho0^(gamma-1)) / ((gamma - 1) rho0^gamma) + 1/rho - 1/rho0 ],
and B [ln(rho/rho0)/rho0 + 1/rho - 1/rho0] for gamma = 1.

A particle whose same-phase neighbours do not span the space (a solitary particle of a fragment,
a one-particle-wide ligament) has no gradient estimate: its strain counts as zero, and the number
of such particles is given per snapshot (`particles_without_gradient`).

Regions: each particle is "liquid" or "gas" (its CompositionType: phase 0 or 1) or in the
"interface" band (a particle with a particle of another phase within the kernel support of the
gradient estimate). Phi_visc and K are split by region; the numerical remainder is a property of
the whole system only (energy moves between regions by pressure and viscous work, which the
snapshots do not record), so it is given in total.

Command line: python -m analysis.energy_budget OUTDIR [--params params.txt] (prints JSON)
"""

import argparse
import json
import os
import sys

import numpy as np

from ics.kernels import kernel_gradient, support_over_h

from .fragments import pairs_within
from .params import as_list, find_params, read_params
from .snapshot import list_snapshots, read_snapshot

KERNEL = 7
"""Wendland C4, the kernel of the gradient estimate."""
GRADIENT_HDX = 1.5
"""h/dx of the gradient estimate (dx from the particle count: dx = L / n**(1/d))."""
SINGULAR_DET = 1e-6
"""A particle's geometric matrix with |det| below this times (trace/d)^d has no gradient estimate."""
RATE_RESOLVED_RATIO = 1.5
"""An interval whose end-point dissipation rates differ by more than this factor is unresolved."""
REGIONS = ("liquid", "gas", "interface")
"""Region names; phases 0 and 1 are liquid and gas, the band is the mixed-kernel particles."""


# ---------------------------------------------------------------- parameters (analysis.params)

def floats(value):
    """A per-phase parameter as a list of floats (one phase: a single number)."""
    return [float(v) for v in as_list(value)]


def phase_constants(params):
    """Return per-phase arrays (rho0, B, gamma, mu) and sigma (0 without SurfaceTensionCoeff)."""
    rho0 = np.array(floats(params["PhaseReferenceDensity"]))
    a = np.array(floats(params["PhaseSoundSpeed"]))
    gamma = np.array(floats(params["PhasePolytropicIndex"]))
    mu = np.array(floats(params.get("PhaseDynamicViscosity", [0.0] * len(rho0))))
    if len(mu) == 1 and len(rho0) > 1:
        mu = np.full(len(rho0), mu[0])
    return rho0, rho0 * a * a / gamma, gamma, mu, float(params.get("SurfaceTensionCoeff", 0.0))


# ---------------------------------------------------------------- per-snapshot estimates

def elastic_energy_density(rho, rho0, B, gamma):
    """e(rho) (energy per mass) of the module docstring, elementwise."""
    shape = np.broadcast(rho, rho0, B, gamma).shape
    rho, rho0, B, gamma = (np.broadcast_to(np.asarray(x, float), shape).ravel() for x in (rho, rho0, B, gamma))
    e = np.log(rho / rho0) / rho0  # gamma = 1
    poly = ~np.isclose(gamma, 1.0)
    r, r0, g = rho[poly], rho0[poly], gamma[poly]
    e[poly] = (r ** (g - 1.0) - r0 ** (g - 1.0)) / ((g - 1.0) * r0**g)
    return (B * (e + 1.0 / rho - 1.0 / rho0)).reshape(shape)


def velocity_gradients(pos, vel, volume, box_size, H, dims, phase=None):
    """Return (grad u (n, dims, dims) with [i, a, b] = d u_a / d x_b, all pairs (i, j), the number
    of particles without an estimate (their grad u is zero)).

    The corrected kernel gradient of the module docstring with support radius H; with
    `phase`, each particle's sums run over the particles of its own phase only (one-sided at
    an interface, still exact for a linear field)."""
    i_all, j_all, d_all = pairs_within(pos, box_size, H)  # d = x_j - x_i
    same = np.ones(len(i_all), bool) if phase is None else phase[i_all] == phase[j_all]
    i, j, d = i_all[same], j_all[same], d_all[same]
    r = np.sqrt(np.einsum("ij,ij->i", d, d))
    # grad_i W(|x_i - x_j|) = W'(r) (x_i - x_j) / r = -W'(r) d / r
    dw = kernel_gradient(KERNEL, dims, r, H)
    gw = -(dw / np.where(r > 0, r, 1.0))[:, None] * d
    n = len(pos)
    du = vel[j] - vel[i]
    geo = np.zeros((n, dims, dims))
    num = np.zeros((n, dims, dims))
    for a in range(dims):
        for b in range(dims):
            # pair (i, j) adds V_j (x_j - x_i)_a gW_b to i and V_i (x_i - x_j)_a (-gW)_b to j:
            # the same product d_a gW_b, weighted by the other particle's volume
            g = d[:, a] * gw[:, b]
            geo[:, a, b] = np.bincount(i, volume[j] * g, n) + np.bincount(j, volume[i] * g, n)
            f = du[:, a] * gw[:, b]
            num[:, a, b] = np.bincount(i, volume[j] * f, n) + np.bincount(j, volume[i] * f, n)
    # a particle whose same-phase neighbours do not span the space (a solitary droplet particle,
    # a one-particle-wide ligament) has no gradient estimate: its strain is left zero and counted
    scale = np.trace(geo, axis1=1, axis2=2) / dims
    det = np.linalg.det(geo)
    good = np.abs(det) > SINGULAR_DET * np.abs(scale) ** dims
    grad = np.zeros_like(num)
    grad[good] = num[good] @ np.linalg.inv(geo[good])
    return grad, (i_all, j_all), int(np.count_nonzero(~good))


def interface_band(phase, pairs, n):
    """Return a boolean mask: particles with a particle of another phase among their pairs."""
    i, j = pairs
    mixed = phase[i] != phase[j]
    band = np.zeros(n, bool)
    band[i[mixed]] = True
    band[j[mixed]] = True
    return band


def region_masks(phase, band):
    """Return {region: mask}: liquid and gas outside the band, and the band."""
    return {"liquid": (phase == 0) & ~band, "gas": (phase == 1) & ~band, "interface": band}


def snapshot_energies(snap, dims, params, interface=None):
    """Return the energies and rates of one snapshot (see the module docstring).

    interface: the interface length (2D) or area (3D) of the snapshot, for E_s (None: E_s = 0).
    Keys: time, kinetic (total and by region), elastic, surface, viscous_rate (total and by
    region), div_u_rms, and the gradient estimate's h."""
    rho0, B, gamma, mu, sigma = phase_constants(params)
    pos = snap["Coordinates"][:, :dims]
    vel = snap["Velocities"][:, :dims]
    m, rho = snap["Masses"], snap["Density"]
    phase = snap.get("CompositionType", np.zeros(len(m), int)).astype(int)
    volume = m / rho
    dx = snap["box_size"] / len(m) ** (1.0 / dims)
    H = support_over_h(KERNEL, dims) * GRADIENT_HDX * dx
    grad, pairs, without = velocity_gradients(pos, vel, volume, snap["box_size"], H, dims, phase)
    S = 0.5 * (grad + np.transpose(grad, (0, 2, 1)))
    phi = 2.0 * mu[phase] * np.einsum("iab,iab->i", S, S) * volume
    ke = 0.5 * m * np.sum(vel * vel, axis=1)
    masks = region_masks(phase, interface_band(phase, pairs, len(m)))
    div = np.trace(grad, axis1=1, axis2=2)
    return {
        "time": float(snap["time"]),
        "kinetic": float(np.sum(ke)),
        "kinetic_by_region": {k: float(np.sum(ke[v])) for k, v in masks.items()},
        "elastic": float(np.sum(m * elastic_energy_density(rho, rho0[phase], B[phase], gamma[phase]))),
        "surface": sigma * float(interface) if interface is not None else 0.0,
        "viscous_rate": float(np.sum(phi)),
        "viscous_rate_by_region": {k: float(np.sum(phi[v])) for k, v in masks.items()},
        "div_u_rms": float(np.sqrt(np.mean(div * div))),
        "particles_without_gradient": without,
        "gradient_h": GRADIENT_HDX * dx,
    }


# ---------------------------------------------------------------- the budget

def interval_integral(rate_a, rate_b, dt):
    """Integral over dt of a positive rate through rate_a and rate_b (exponential in between)."""
    if rate_a <= 0.0 or rate_b <= 0.0 or abs(rate_a - rate_b) <= 1e-9 * max(rate_a, rate_b):
        return 0.5 * (rate_a + rate_b) * dt
    return (rate_a - rate_b) * dt / np.log(rate_a / rate_b)


def resolved(rate_a, rate_b):
    """True when the two end rates are within RATE_RESOLVED_RATIO of each other."""
    lo, hi = sorted((abs(rate_a), abs(rate_b)))
    return hi <= RATE_RESOLVED_RATIO * lo


def budget(rows):
    """Return the interval budget of per-snapshot rows (snapshot_energies dicts, in time order).

    Per interval: dt, kinetic_lost (-dK), elastic_change, surface_change, viscous (the
    trapezoidal integral of Phi_visc, also by region), numerical (the remainder). Totals over
    the run and fractions of the initial kinetic energy K0 (`*_fraction_final`)."""
    k0 = rows[0]["kinetic"]
    intervals = []
    for a, b in zip(rows[:-1], rows[1:]):
        dt = b["time"] - a["time"]
        viscous = interval_integral(a["viscous_rate"], b["viscous_rate"], dt)
        by_region = {r: interval_integral(a["viscous_rate_by_region"][r], b["viscous_rate_by_region"][r], dt)
                     for r in REGIONS}
        lost = a["kinetic"] - b["kinetic"]
        d_el = b["elastic"] - a["elastic"]
        d_s = b["surface"] - a["surface"]
        intervals.append({
            "t_start": a["time"], "t_end": b["time"],
            "kinetic_lost": lost, "elastic_change": d_el, "surface_change": d_s,
            "viscous": viscous, "viscous_by_region": by_region,
            "kinetic_change_by_region": {r: b["kinetic_by_region"][r] - a["kinetic_by_region"][r] for r in REGIONS},
            "numerical": lost - d_el - d_s - viscous,
            "resolved": resolved(a["viscous_rate"], b["viscous_rate"]),
        })
    unresolved = [k for k, iv in enumerate(intervals) if not iv["resolved"]]
    tail = [iv for iv in intervals if iv["resolved"]]
    keys = ("kinetic_lost", "elastic_change", "surface_change", "viscous", "numerical")
    total = {key: float(sum(iv[key] for iv in intervals)) for key in keys}
    total_region = {r: float(sum(iv["viscous_by_region"][r] for iv in intervals)) for r in REGIONS}
    out = {
        "kinetic_initial": k0,
        "intervals": intervals,
        "totals": total,
        "viscous_by_region": total_region,
        "unresolved_intervals": len(unresolved),
        "first_resolved": tail[0]["t_start"] if tail else None,
        "totals_resolved": {key: float(sum(iv[key] for iv in tail)) for key in keys},
    }
    scale = k0 if k0 > 0 else 1.0
    out["kinetic_lost_fraction_final"] = total["kinetic_lost"] / scale
    out["viscous_dissipation_fraction_final"] = total["viscous"] / scale
    out["surface_energy_change_fraction_final"] = total["surface_change"] / scale
    out["elastic_energy_change_fraction_final"] = total["elastic_change"] / scale
    out["numerical_dissipation_fraction_final"] = total["numerical"] / scale
    for r in REGIONS:
        out[f"viscous_dissipation_fraction_{r}_final"] = total_region[r] / scale
    out["numerical_dissipation_fraction_resolved_final"] = out["totals_resolved"]["numerical"] / scale
    out["viscous_dissipation_fraction_resolved_final"] = out["totals_resolved"]["viscous"] / scale
    out["kinetic_lost_fraction_resolved_final"] = out["totals_resolved"]["kinetic_lost"] / scale
    return out


def analyse(outdir, params=None, interfaces=None, dims=None):
    """Return the budget of every snapshot of OUTDIR (params: dict or None for its params.txt).

    interfaces: per-snapshot interface measures (2D length, 3D area) for E_s, or None (E_s = 0).
    dims: spatial dimension (default: the snapshot header's Spatial_Dimension, else from z)."""
    if params is None:
        path = find_params(outdir)
        if path is None:
            raise FileNotFoundError(f"{outdir}: no params.txt in it or in the folder above; pass --params")
        params = read_params(path)
    rows = []
    for k, path in enumerate(list_snapshots(outdir)):
        snap = read_snapshot(path)
        d = dims or int(snap["header"].get("Spatial_Dimension", 3 if np.any(snap["Coordinates"][:, 2]) else 2))
        rows.append(snapshot_energies(snap, d, params, None if interfaces is None else interfaces[k]))
    if len(rows) < 2:
        raise ValueError(f"{outdir}: the budget needs at least two snapshots, found {len(rows)}")
    result = budget(rows)
    result["snapshots"] = rows
    return result


def main(argv=None):
    """Print the energy budget of OUTDIR as JSON (without surface energy: pass no interface)."""
    parser = argparse.ArgumentParser(prog="python -m analysis.energy_budget", description=__doc__.split("\n")[0])
    parser.add_argument("outdir", help="run OutputDir holding snapshot_NNN.hdf5")
    parser.add_argument("--params", help="the run's params.txt (default: in OUTDIR or the folder above)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    params = read_params(args.params) if args.params else None
    result = analyse(args.outdir, params)
    result.pop("snapshots")
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
