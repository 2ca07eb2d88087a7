"""The minimax polynomials of the kernel's exponentials (crates/gravkernel/src/kernel/exp.rs):
p of degree n for e^(-c u) on [-h, h] in relative error (Remez exchange in mpmath at 60
digits, the interval widened by 1e-6), its coefficients rounded to doubles, and the rounded
polynomial's relative error measured on 20001 points (evaluated exactly).

Usage: python3 scripts/exp_minimax.py C H DEGREE, C and H as "ln2/N", "ln2" or a number:
  EXP2_NEG_SIXTEENTHS  ln2/16 0.5 6
  EXP2_NEG             ln2    0.5 11
  EXP_NEG_MINIMAX      1      ln2/2 11
"""
import sys
import mpmath as mp

mp.mp.dps = 60


def parse(text):
    if text.startswith("ln2"):
        return mp.log(2) / (int(text.split("/")[1]) if "/" in text else 1)
    return mp.mpf(text)


SCALE = parse(sys.argv[1])


def remez(h, n, iters=40):
    f = lambda u: mp.exp(-u * SCALE)
    m = n + 2
    ref = [h * mp.cos(mp.pi * (m - 1 - i) / (m - 1)) for i in range(m)]
    grid = [h * mp.cos(mp.pi * (1 - mp.mpf(i) / 20000)) for i in range(20001)]
    for _ in range(iters):
        A = mp.matrix(m, m)
        b = mp.matrix(m, 1)
        for i, u in enumerate(ref):
            for k in range(n + 1):
                A[i, k] = u**k
            A[i, n + 1] = -((-1) ** i) * f(u)
            b[i] = f(u)
        sol = mp.lu_solve(A, b)
        c = [sol[k] for k in range(n + 1)]
        E = sol[n + 1]
        vals = [(mp.polyval(c[::-1], u) - f(u)) / f(u) for u in grid]
        ext, i = [], 0
        while i < len(grid):
            j, s, best = i, mp.sign(vals[i]), i
            while j < len(grid) and mp.sign(vals[j]) == s:
                if abs(vals[j]) > abs(vals[best]):
                    best = j
                j += 1
            ext.append(best)
            i = j
        while len(ext) > m:
            ext.pop(0 if abs(vals[ext[0]]) < abs(vals[ext[-1]]) else -1)
        ref = [grid[e] for e in ext]
        maxerr = max(abs(v) for v in vals)
        if abs(maxerr - abs(E)) < 1e-4 * abs(E):
            break
    return c, E, maxerr


def measure(h, desc):
    worst = 0
    for i in range(20001):
        u = -h + 2 * h * mp.mpf(i) / 20000
        worst = max(worst, abs((mp.polyval([mp.mpf(x) for x in desc], u) - mp.exp(-u * SCALE)) / mp.exp(-u * SCALE)))
    return worst


if __name__ == "__main__":
    h = parse(sys.argv[2]) * (1 + mp.mpf("1e-6"))
    n = int(sys.argv[3])
    c, E, maxerr = remez(h, n)
    desc = [float(x) for x in reversed(c)]
    print(f"c = {sys.argv[1]}, h = {sys.argv[2]}, degree {n}: minimax relative error "
          f"{mp.nstr(abs(E), 4)} (grid {mp.nstr(maxerr, 4)}) = {mp.nstr(abs(E) / mp.mpf(2)**-53, 3)} ulp")
    print(f"with the coefficients rounded to doubles: {mp.nstr(measure(h, desc), 4)}")
    for x in desc:
        print(f"    {x!r},")
