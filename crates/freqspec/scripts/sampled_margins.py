#!/usr/bin/env python3
"""Independent check of freqspec's sampled-loop margins (issue 11) with python-control.

Eq. 32's PID, Kp (1 + 1/(Ti s) + Td s)/(Tf s + 1) with Kp = 1853.4, Ti = 1073.7, Td = 0.0413,
Tf = min(Ti, Td)/10, on 1/s^2: the continuous phase margin, and the margin of the loop sampled
at fs (controller by Tustin, plant by zero-order hold, python-control's `c2d`).

Run (installs its own packages into a virtual environment; not part of `cargo test`):

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install control numpy scipy
    /tmp/venv/bin/python crates/freqspec/scripts/sampled_margins.py
"""
import control as ct

KP, TI, TD = 1853.4, 1073.7, 0.0413
TF = min(TI, TD) / 10.0

c = ct.tf([KP * TI * TD, KP * TI, KP], [TI * TF, TI, 0.0])
g = ct.tf([1.0], [1.0, 0.0, 0.0])
gm, pm, wcg, wcp = ct.margin(c * g)
print(f"continuous: PM {pm:.4f} deg at {wcp:.4f} rad/s")
# At 1e5 Hz python-control's margin() reports a spurious crossover near 0.004 rad/s (the
# polynomial coefficients of the sampled loop are ill-conditioned), so it stops at 1e4 Hz.
for fs in [1000.0, 1e4]:
    t = 1.0 / fs
    cd = ct.c2d(c, t, method="tustin")
    gd = ct.c2d(g, t, method="zoh")
    gm, pm, wcg, wcp = ct.margin(cd * gd)
    print(f"fs = {fs:g} Hz: PM {pm:.4f} deg at {wcp:.4f} rad/s (ZOH of 1/s^2: {gd.num[0][0]} / {gd.den[0][0]})")
