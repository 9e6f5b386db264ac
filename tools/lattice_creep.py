"""The steady creep of an infinite yield-stress layer below its friction threshold, solved for the
code's own pair sums on a lattice (docs/model.md (12), (25), (27); §8.1b): the velocity gradient
L_i = sum_j V_j (u_j - u_i) (x) grad_i W_ij, tau = 2 mu_eff D' with the modified HBP law (p+ the
overburden, tau_y = p sin(phi)), the divergence sum_j V_j (tau_i + tau_j) . grad_i W_ij / rho and
the odd-even term with the law's tangent viscosity, Wendland C2. The layer is uniform along the
slope, so one unknown per particle layer: Newton on the layers' velocities until the pair forces
balance gravity. The boundary layers below are at rest (wall_velocity = "at_rest") or take the
mirror image of the fluid layer at their ghost (--mirrored); wall-wall pairs add nothing, as in
the solver. Prints the layers' velocities against the law's closed form (docs/analytic.md 7.2):
gd = -ln(1 - tan(theta)/sin(phi))/m at every depth, u = gd (z - z_wall) from the no-slip plane
on the boundary surface, half a spacing above the top wall layer.

What it is for: telling the discretisation's share of a slope layer's creep from the dynamics'
(the periodic box layers of test_yield_creep creep within 3% of its figures). Pure Python, no
dependencies: python3 tools/lattice_creep.py --layers 3 6 12 [--mirrored] [--terrain].
"""
import math
def run(theta_deg=10, phi_deg=20, N=6, coef_h=1.73, dp=0.2, sheared=True, nw=None, wall_p=1.0, p_ratio=None,
        m=100.0, mu=0.02, n=1.05, rho=2000.0, g=9.81, odd_even=True, wall_law=True, verbose=True, fluid_z0=1.0, mirror=False, wall_p_mirror=False, wall_tau_mirror=False, transfer=False, skip_ww=True):
    th = math.radians(theta_deg); sphi = math.sin(math.radians(phi_deg))
    h = coef_h*dp; sup = 2*h
    tanth = math.tan(th) if sheared else 0.0
    cth = math.cos(th) if sheared else 1.0
    if nw is None: nw = max(1, math.ceil(sup/(dp*cth) - 1e-9))
    V = dp**3
    t = (math.cos(th), 0.0, -math.sin(th)) if sheared else (1.0, 0.0, 0.0)
    gt = g*math.sin(th)
    gn = g*math.cos(th)
    # layers: walls l = 0, -1, .. -(nw-1) ; fluid l = 1..N  (positions z = l dp (+ fluid_z0-1)dp for fluid)
    layers = [-(k) for k in range(nw)][::-1] + list(range(1, N+1))
    def zof(l): return l*dp if l <= 0 else (l - 1 + fluid_z0)*dp
    # neighbour offsets: for particle in layer l at column 0, neighbours (i,j,l')
    R = int(math.ceil(sup/dp)) + 1
    def F(r):
        q = r/h
        if q >= 2: return 0.0
        a = 1 - 0.5*q
        return -105.0/(16*math.pi*h**5)*a**3
    nbr = {}
    for l in layers:
        lst = []
        for i in range(-R, R+1):
            for j in range(-R, R+1):
                for l2 in layers:
                    if i == 0 and j == 0 and l2 == l: continue
                    dx = -(i*dp); dy = -(j*dp); dz = zof(l) - (zof(l2) - i*dp*tanth)
                    r = math.sqrt(dx*dx+dy*dy+dz*dz)
                    if r >= sup: continue
                    lst.append((l2, dx, dy, dz, F(r)))
        nbr[l] = lst
    # normal height of fluid layer above the surface: top of fluid
    def normal_h(l): return zof(l)*cth  # relative
    top = normal_h(N) + 0.5*dp*cth
    def pres(l):
        if l >= 1:
            ob = rho*gn*(top - normal_h(l))
            return ob*(p_ratio[l-1] if p_ratio else 1.0)
        if wall_p_mirror: return pres(min(N, 1 - l))
        return wall_p*rho*gn*(top - normal_h(0))
    def law(gd, p):
        ty = max(p, 0)*sphi
        gd = max(gd, 1e-12)
        mue = mu*gd**(n-1) + ty*(1-math.exp(-m*gd))/gd
        mut = n*mu*gd**(n-1) + ty*m*math.exp(-m*gd)
        return mue, mut
    def evaluate(U):
        def wallU(l):
            if not mirror: return 0.0
            k = min(N, 1 - l)  # mirror of wall layer l across the plane between layers 0 and 1
            return -U[k-1]
        u = {l: ((U[l-1]*t[0], 0.0, U[l-1]*t[2]) if l >= 1 else (wallU(l)*t[0], 0.0, wallU(l)*t[2])) for l in layers}
        L = {}
        for l in layers:
            Li = [0.0]*9
            for (l2, dx, dy, dz, f) in nbr[l]:
                if skip_ww and l <= 0 and l2 <= 0: continue
                du = [u[l2][a]-u[l][a] for a in range(3)]
                gw = (f*dx, f*dy, f*dz)
                for a in range(3):
                    for b in range(3):
                        Li[3*a+b] += V*du[a]*gw[b]
            L[l] = Li
        tau = {}; mue = {}; mut = {}; gds = {}
        for l in layers:
            Li = L[l]; tr = (Li[0]+Li[4]+Li[8])/3
            D = [[0.5*(Li[3*a+b]+Li[3*b+a]) - (tr if a == b else 0) for b in range(3)] for a in range(3)]
            gd = math.sqrt(2*sum(D[a][b]**2 for a in range(3) for b in range(3)))
            if l <= 0 and not wall_law:
                me, mt = 0.0, 0.0
            else:
                me, mt = law(gd, pres(l))
            gds[l] = gd; mue[l] = me; mut[l] = mt
            tau[l] = [[2*me*D[a][b] for b in range(3)] for a in range(3)]
        if wall_tau_mirror:
            for l in layers:
                if l <= 0:
                    k = min(N, 1 - l); tau[l] = tau[k]; mut[l] = mut[k]
        acc = {}
        rows = list(range(1, N+1)) + ([l for l in layers if l <= 0] if transfer else [])
        for l in rows:
            a_ = [0.0, 0.0, 0.0]
            for (l2, dx, dy, dz, f) in nbr[l]:
                d = (dx, dy, dz)
                S = [[tau[l][a][b]+tau[l2][a][b] for b in range(3)] for a in range(3)]
                p = [sum(S[a][b]*d[b] for b in range(3)) for a in range(3)]
                if odd_even:
                    r2 = dx*dx+dy*dy+dz*dz
                    k = (mut[l]+mut[l2])*r2/(r2+0.01*h*h)
                    hh = [sum(0.5*(L[l][3*a+b]+L[l2][3*a+b])*d[b] for b in range(3)) for a in range(3)]
                    uij = [u[l][a]-u[l2][a] for a in range(3)]
                    for a in range(3): p[a] += k*(uij[a]-hh[a])
                for a in range(3): a_[a] += f*V*p[a]
            acc[l] = sum(a_[a]*t[a] for a in range(3))/rho + (gt if l >= 1 else 0.0)
        if transfer:
            for l in layers:
                if l <= 0:
                    k = 1 - l
                    if k <= N: acc[k] -= acc[l]
                    del acc[l]
        return acc, gds, mue
    # Newton on U
    r_ = math.tan(th)/sphi
    gdlaw = -math.log(1-r_)/m
    U = [gdlaw*(normal_h(l) - normal_h(0) - 0.5*dp*cth) for l in range(1, N+1)]
    U = [max(x, 1e-5) for x in U]
    for it in range(60):
        acc, gds, _ = evaluate(U)
        res = [acc[l] for l in range(1, N+1)]
        nr = max(abs(x) for x in res)
        if nr < 1e-9: break
        J = [[0.0]*N for _ in range(N)]
        for k in range(N):
            Up = list(U); e = 1e-7*max(1e-3, abs(U[k])); Up[k] += e
            ap, _, _ = evaluate(Up)
            for l in range(N): J[l][k] = (ap[l+1]-res[l])/e
        # solve J dU = -res (Gauss)
        A = [J[l][:] + [-res[l]] for l in range(N)]
        for c in range(N):
            piv = max(range(c, N), key=lambda r: abs(A[r][c])); A[c], A[piv] = A[piv], A[c]
            for r in range(N):
                if r != c:
                    fct = A[r][c]/A[c][c]
                    for cc in range(c, N+1): A[r][cc] -= fct*A[c][cc]
        dU = [A[l][N]/A[l][l] for l in range(N)]
        lam = 1.0
        U = [U[l]+lam*dU[l] for l in range(N)]
    acc, gds, mue = evaluate(U)
    Hn = N*dp*cth
    ulaw = 0.5*gdlaw*Hn
    mean = sum(U)/N
    if verbose:
        print(f"N={N} theta={theta_deg} coef_h={coef_h} sheared={sheared} nw={nw} wall_p={wall_p} odd_even={odd_even}: resid {max(abs(acc[l]) for l in acc):.2e}")
        print("  U [mm/s]:", " ".join(f"{1e3*x:.2f}" for x in U), f" mean {1e3*mean:.2f} vs law {1e3*ulaw:.2f} ({mean/ulaw:.2f}x)")
        print("  gd     :", " ".join(f"{gds[l]:.4f}" for l in range(1, N+1)), " walls:", " ".join(f"{gds[l]:.4f}" for l in layers if l <= 0), f" law {gdlaw:.4f}")
    return mean/ulaw, U
if __name__ == "__main__":
    import argparse
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--layers", type=int, nargs="+", default=[3, 6, 12])
    a.add_argument("--theta", type=float, default=10.0, help="slope [deg]")
    a.add_argument("--phi", type=float, default=20.0, help="friction angle [deg]")
    a.add_argument("--coef-h", type=float, default=1.73)
    a.add_argument("--dp", type=float, default=0.2)
    a.add_argument("--terrain", action="store_true", help="vertical terrain columns (a sheared lattice), not a flat bed")
    a.add_argument("--mirrored", action="store_true", help="wall_velocity = mirrored (28b)")
    a.add_argument("--wall-p", type=float, default=1.0, help="wall pressure / the overburden at the bed")
    o = a.parse_args()
    for n in o.layers:
        run(theta_deg=o.theta, phi_deg=o.phi, N=n, coef_h=o.coef_h, dp=o.dp, sheared=o.terrain, mirror=o.mirrored, wall_p=o.wall_p)
