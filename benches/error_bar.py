"""What the default numerical error bar costs, and how honest it is.

    python benches/error_bar.py                  # cost, the contract over 60 setups, honesty
    python benches/error_bar.py --quick          # fewer repeats, one seed
    python benches/error_bar.py --cost-only      # the bar's cost on the Table 2 sweep alone
    python benches/error_bar.py --contract-only --setups 50 --model 1d --most-angles 512
                                                 # the test's table (test_error_bar_contract.py)

The contract (issue 23, docs/design.md#error-model): random setups (one or two bars, point
clouds, cylinders with holes, gaps to contact from 2 mm to 5 m, every configuration, n = 1..8)
at the default resolution, against references with exact prism bars and refined rules
(``python_tests/_error_bar_study.py``): the coverage per regime, the median bar/error and the
share of bars over 1000 times the error.

Cost: the 31-distance Table 2 sweep at the default resolution (3D and 1D detector models), one
thread, CPU time, with and without the bar (interleaved; the round-off scale inside the extension is not switched off by
``error_bar=False``, so compare the extension against a build without it for that part).
Honesty: the random cases of ``python_tests/test_error_bar.py`` (run from the repository
root), the fraction where the bar covers the error against a run refined twofold on every
axis, the fraction where it covers it or declares the value noise, the fraction without a
bound, and the coverage and median ratio of the finite bars.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

import numpy as np

import gravpy


def cost(repeats: int) -> None:
    """Print the CPU time of the Table 2 sweep with and without the error bar, per model."""
    d = np.linspace(0.3, 0.6, 31)
    for model in ("3d", "1d"):
        res = gravpy.Resolution.default().replace(model=model)
        gravpy.sweep(d0=d[:2], threads=1, resolution=res)
        on, off = [], []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for _ in range(repeats):
                t = time.process_time()
                gravpy.sweep(d0=d, threads=1, resolution=res, error_bar=False)
                off.append(time.process_time() - t)
                t = time.process_time()
                gravpy.sweep(d0=d, threads=1, resolution=res)
                on.append(time.process_time() - t)
        print(f"Table 2 sweep ({model} model, 31 d0, 8 configs, n = 2, 4), one thread, CPU s: "
              f"without the bar {np.median(off):.3f}, with {np.median(on):.3f} (medians of "
              f"{repeats}): +{100 * (np.median(on) / np.median(off) - 1):.1f} %")


def honesty(seeds: list[int], cases: int) -> None:
    """Print the coverage, the share without a bound and the median overestimate of the finite
    bars over random cases, per seed."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python_tests"))
    from test_error_bar import _honesty_ratios

    for seed in seeds:
        ratios, unknown, infinite, _ = _honesty_ratios(cases, seed)
        finite = ~infinite
        print(f"seed {seed}: {cases} cases, bound >= observed {100 * np.mean(ratios >= 1):.1f} %, "
              f"or declared noise {100 * np.mean((ratios >= 1) | unknown):.1f} %; no bound "
              f"{100 * np.mean(infinite):.1f} %; finite bars cover "
              f"{100 * np.mean(ratios[finite] >= 1):.1f} %, median bound/observed "
              f"{np.median(ratios[finite & np.isfinite(ratios)]):.1f}")


def contract(setups: int, seed: int, model: str, most_angles: int) -> None:
    """Print the coverage per regime and the tightness of the default bar over random setups."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python_tests"))
    from _error_bar_study import format_summary, study, summarise

    t = time.perf_counter()
    base = gravpy.Resolution.default().replace(model=model)
    entries = study(setups, seed, base, most_angles)
    print(f"error bar contract: {setups} random setups (seed {seed}), {model} detector model, "
          f"references of at most {most_angles} angles, {entries.error.size} entries, "
          f"{time.perf_counter() - t:.0f} s (gravpy {gravpy.__version__} from "
          f"{Path(gravpy.__file__).parent})")
    print(format_summary(summarise(entries)))


def main() -> None:
    """Run the cost, contract and honesty measurements."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="one seed, fewer repeats")
    p.add_argument("--contract-only", action="store_true", help="only the contract's table")
    p.add_argument("--cost-only", action="store_true", help="only the cost on the Table 2 sweep")
    p.add_argument("--setups", type=int, default=60, help="random setups of the contract")
    p.add_argument("--seed", type=int, default=23, help="seed of the contract's setups")
    p.add_argument("--model", choices=("3d", "1d"), default="3d",
                   help="detector model of the base resolution (default: the default's, 3d)")
    p.add_argument("--most-angles", type=int, default=2048,
                   help="angles of the first reference at the most (a case that needs more is left undecided)")
    args = p.parse_args()
    if args.setups < 1:
        p.error("--setups must be at least 1")
    if not 64 <= args.most_angles <= 16384:
        p.error("--most-angles must be from 64 to 16384")
    if not args.contract_only:
        cost(3 if args.quick else 7)
    if args.cost_only:
        return
    contract(args.setups, args.seed, args.model, args.most_angles)
    if not args.contract_only:
        honesty([20261216] if args.quick else [20261216, 1, 2, 3, 4, 5], 96)


if __name__ == "__main__":
    main()
