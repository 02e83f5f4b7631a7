"""CasADi's generated C for TN D-5117's phase-4 model, timed per call.

The same work as row 2 of `models/benches/peers.rs` for `launch_singular_free`
(12 equations, 42 Jacobian nonzeros): the Hamiltonian
H = lambda.(-gm r/|r|^3 + a lambda/|lambda|) + mu.v over x = [r, v, mu, lambda],
x' = [dH/dmu, dH/dlambda, -dH/dr, -dH/dv] and its sparse Jacobian, built as CasADi
SX, emitted by `CodeGenerator`, compiled with `gcc -O3 -march=native` and timed
in a C loop that perturbs the input on every call (driver.c). gm = 1 and
a = 0.01 are folded into CasADi's code as constants (costate's code takes them
as parameters).

Usage (CasADi 3.8.2 in a virtual environment outside the repository, gcc):
    python launch_casadi.py [NCALLS [NBATCH]]
It writes the generated code and the binary to a temporary directory and
prints the median, minimum and maximum ns per call over NBATCH batches.
"""
import os
import subprocess
import sys
import tempfile

import casadi as ca

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ncalls = sys.argv[1] if len(sys.argv) > 1 else "2000000"
    nbatch = sys.argv[2] if len(sys.argv) > 2 else "7"
    x = ca.SX.sym("x", 12)
    r, v, mu, lam = x[0:3], x[3:6], x[6:9], x[9:12]
    gm, a = 1.0, 0.01
    rn = ca.sqrt(ca.dot(r, r))
    ln = ca.sqrt(ca.dot(lam, lam))
    H = ca.dot(lam, -gm * r / rn**3 + a * lam / ln) + ca.dot(mu, v)
    f = ca.vertcat(ca.gradient(H, mu), ca.gradient(H, lam),
                   -ca.gradient(H, r), -ca.gradient(H, v))
    J = ca.jacobian(f, x)
    frhs = ca.Function("launch_rhs", [x], [f])
    fjac = ca.Function("launch_rhsjac", [x], [f, J])
    with tempfile.TemporaryDirectory() as d:
        cg = ca.CodeGenerator("launch_gen.c")
        cg.add(frhs)
        cg.add(fjac)
        cg.generate(d + os.sep)
        cmd = ["gcc", "-O3", "-march=native", f"-DJNNZ={J.nnz()}",
               os.path.join(HERE, "driver.c"), "launch_gen.c", "-o", "driver", "-lm"]
        subprocess.run(cmd, cwd=d, check=True)
        out = subprocess.run([os.path.join(d, "driver"), ncalls, nbatch], cwd=d,
                             capture_output=True, text=True, check=True).stdout
    print(f"# CasADi {ca.__version__}: 12 equations, Jacobian nnz {J.nnz()}, "
          f"SX instructions rhs {frhs.n_instructions()}, rhs+jac {fjac.n_instructions()}")
    print("| what | ns per call, median (min..max) |")
    print("|---|---|")
    for line in out.splitlines():
        label, med, mn, mx = line.split()[:4]
        print(f"| {label} | {float(med):.1f} ({float(mn):.1f}..{float(mx):.1f}) |")


if __name__ == "__main__":
    main()
