//! `report.md`: every paper number beside ours, with ratios.

use std::fmt::Write as _;

use delta_pid::controllers::ROBUST_PID_EQ32;
use delta_pid::freqspec::{ConstraintKind, SpecReport};
use delta_pid::reproduction::{PAPER_EQ32_FREQUENCY, Reproduction, TrackingRun, ratios};
use delta_pid::simulation::ScenarioKind;
use delta_pid::tuning::BEST_KNOWN;

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "**no**" }
}

/// The markdown report of `r`; `files` are the files written before it (figures and CSVs are
/// linked when present).
pub(super) fn report(r: &Reproduction, files: &[String]) -> String {
    let mut o = String::new();
    let w = &mut o;
    let _ = writeln!(
        w,
        "# Reproduction of Pak, Kong & Ri (2023)\n\n\
         Y.-J. Pak, Y.-S. Kong and J.-S. Ri, \"Robust PID optimal tuning of a Delta parallel robot based on a\n\
         hybrid optimization algorithm of PSO and DE\", *Robotica* 41, 1159–1178 (2023),\n\
         doi:10.1017/S0263574722001606.\n\n\
         Written by `delta-pid reproduce` ({} tuning seeds per algorithm). Every number below comes from\n\
         this run; `results.json` holds them all, the CSV files the series behind each figure.\n",
        r.seeds
    );
    let _ = writeln!(
        w,
        "## Conventions\n\n\
         SI units; angles in degrees in tables. Joint angles positive downward; Eq. 32 in standard form with\n\
         Tf = min(Ti, Td)/10 = 0.00413 (eq. 23); the gains of [2] read as parallel-form Kp, Ki, Kd; no\n\
         feed-forward in the tracking loop; the flat-phase band is ωcg·10^±0.125; the suprema of |T| and |S|\n\
         are over the half-lines. Each choice and why: `PAPER-NOTES.md` (points 1–19), the map from the\n\
         paper to the code: `docs/paper-map.md`, the design: `docs/architecture.md`, details of the\n\
         tuning and tracking pipelines: `docs/tuning.md`, `docs/tracking.md`.\n"
    );

    // Frequency domain.
    let f = &r.frequency;
    let e = &f.robust_pid.report;
    let p = PAPER_EQ32_FREQUENCY;
    let _ = writeln!(
        w,
        "## Eq. 32 in the frequency domain (Figs. 6–8)\n\n\
         | quantity | paper | ours | ours/paper |\n|---|---|---|---|"
    );
    for (name, paper, ours) in [
        (
            "phase margin (°), Fig. 6",
            p.phase_margin_deg,
            e.phase_margin_deg,
        ),
        (
            "gain crossover ωcg (rad/s), Fig. 6",
            p.gain_crossover_rad_s,
            e.gain_crossover,
        ),
        ("\\|T(j350)\\| (dB), Fig. 7", p.t_at_wt_db, e.t_at_wt_db),
        ("\\|S(j10)\\| (dB), Fig. 8", p.s_at_ws_db, e.s_at_ws_db),
    ] {
        let _ = writeln!(w, "| {name} | {paper} | {ours:.3} | {:.4} |", ours / paper);
    }
    let _ = writeln!(
        w,
        "\nEq. 32 satisfies specs (a)–(e): {}. Its flat-phase cost is J = {:.5}. The paper prints\n\
         ωcg = 76.6 rad/s; with Tf = 0.00413 from eq. 23 the crossover is {:.3} rad/s, i.e. the\n\
         printed value is rounded up.\n",
        yes(e.feasible()),
        e.cost,
        e.gain_crossover
    );
    let b = &f.angel_viola.report;
    let bp = &f.angel_viola_printed.report;
    let baseline_tf = f.angel_viola.controller.tf();
    let _ = writeln!(
        w,
        "The baseline of [2] (parallel form) on 1/s², with the printed gains and Tf = 0.0069:\n\
         PM = {:.2}°, ωcg = {:.2} rad/s, |S(j10)| = {:.2} dB (PAPER-NOTES check values: 53.85°,\n\
         39.82 rad/s, −13.84 dB). With the unrounded pole-placement gains and Tf = (Kd/Kp)/10 = {:.6}\n\
         used in the simulations: PM = {:.2}°, ωcg = {:.2} rad/s, |S(j10)| = {:.2} dB. Either way spec (b)\n\
         (ωcg ≥ 50 rad/s) violated: {}; spec (e) (|S| ≤ −15 dB on [0, 10] rad/s) violated: {}.\n",
        bp.phase_margin_deg,
        bp.gain_crossover,
        bp.s_at_ws_db,
        baseline_tf,
        b.phase_margin_deg,
        b.gain_crossover,
        b.s_at_ws_db,
        yes(violated(b, ConstraintKind::GainCrossoverLow)
            && violated(bp, ConstraintKind::GainCrossoverLow)),
        yes(violated(b, ConstraintKind::DisturbanceRejection)
            && violated(bp, ConstraintKind::DisturbanceRejection)),
    );

    // Best solution vs Eq. 32.
    let _ = writeln!(
        w,
        "## The best solution of eq. 29 vs Eq. 32 (PAPER-NOTES point 14)\n\n\
         | controller | Kp | Ti (s) | Td (s) | Tf (s) | cost J | PM (°) | ωcg (rad/s) | sup\\|T\\|, ω≥ωt (dB) | sup\\|S\\|, ω≤ωs (dB) | feasible |\n\
         |---|---|---|---|---|---|---|---|---|---|---|"
    );
    let best = &f.best_known.report;
    for (name, g, s) in [
        ("Eq. 32 (paper)", ROBUST_PID_EQ32, e),
        ("best known (long multi-start search)", BEST_KNOWN, best),
        (
            "tuned in this run (best PSO-DE seed)",
            r.tuning.tuned_gains,
            &f.tuned.report,
        ),
    ] {
        let _ = writeln!(
            w,
            "| {name} | {:.4} | {:.6} | {:.6} | {:.6} | {:.5} | {:.2} | {:.2} | {:.2} | {:.2} | {} |",
            g.kp(),
            g.ti(),
            g.td(),
            g.tf(),
            s.cost,
            s.phase_margin_deg,
            s.gain_crossover,
            s.t_max_db,
            s.s_max_db,
            yes(s.feasible())
        );
    }
    let _ = writeln!(
        w,
        "\nEq. 32's cost is {:.1}× the best known. The lowest feasible cost any run of this study reached\n\
         is {:.5} ({}).\n",
        e.cost / best.cost,
        r.tuning.lowest_cost_found,
        if r.tuning.lowest_cost_found < best.cost * (1.0 - 1e-9) {
            "**below the best known: the search in docs/tuning.md should be rerun**"
        } else {
            "not below the best known"
        }
    );

    // Fig. 5.
    let st = &r.tuning.study;
    let _ = writeln!(
        w,
        "## Fig. 5 made quantitative\n\n\
         NP = {}, {} generations, {} seeds per algorithm; success = feasible and J ≤ (1 + {}) · J*, with\n\
         J* = {:.5} the best known cost.\n\n\
         | algorithm | success rate | median J | quartiles of J | feasible runs | median evaluations |\n\
         |---|---|---|---|---|---|",
        st.population(),
        st.config.generation_budget(),
        r.seeds,
        st.tolerance,
        st.reference_cost
    );
    for a in &st.algorithms {
        let _ = writeln!(
            w,
            "| {} | {}/{} ({:.0} %) | {:.5} | [{:.5}, {:.5}] | {:.0} % | {:.0} |",
            a.algorithm.key().to_uppercase(),
            a.successes,
            a.runs.len(),
            100.0 * a.success_rate,
            a.cost.median,
            a.cost.q1,
            a.cost.q3,
            100.0 * a.feasible_rate,
            a.median_evaluations
        );
    }
    for b in &r.tuning.beyond_the_paper {
        let _ = writeln!(
            w,
            "| {} (beyond the paper) | {}/{} ({:.0} %) | {:.5} | [{:.5}, {:.5}] | {:.0} % | {:.0} |",
            b.algorithm.key().to_uppercase(),
            b.successes,
            b.runs,
            100.0 * b.successes as f64 / b.runs.max(1) as f64,
            b.cost.median,
            b.cost.q1,
            b.cost.q3,
            100.0 * b.feasible_rate,
            b.median_evaluations
        );
    }
    if let Some(b) = r.tuning.beyond_the_paper.first() {
        let _ = writeln!(
            w,
            "\nRows marked *beyond the paper* are swarm-opt's other algorithms on the same problem and seeds,\n\
             each with a budget of {} evaluations (the paper's NP × (generations + 1)); jDE with NP 50,\n\
             the others with their defaults. They are not used for the tuned gains.",
            b.budget
        );
    }
    let _ = writeln!(
        w,
        "\nThe paper shows one convergence curve per algorithm (Fig. 5) and claims PSO-DE converges best;\n\
         the table above is that claim measured over seeds.\n"
    );

    // Tables IV and VI.
    for (kind, table) in [
        (ScenarioKind::Nominal, "Table IV (nominal)"),
        (
            ScenarioKind::Robustness,
            "Table VI (robustness: noise ±0.1°, disturbance on [4, 8] s, nominal plant masses)",
        ),
    ] {
        let rows: Vec<&TrackingRun> = r.tracking.iter().filter(|t| t.scenario == kind).collect();
        let _ = writeln!(
            w,
            "## {table}\n\n\
             RMS errors over the 1 kHz samples of [0, 12] s; position in mm, joints in degrees.\n\n\
             | controller | | x | y | z | θ1 | θ2 | θ3 |\n|---|---|---|---|---|---|---|---|"
        );
        for t in &rows {
            let m = &t.metrics;
            let _ = writeln!(
                w,
                "| {} | ours | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
                t.controller.label(),
                m.rms_position_mm[0],
                m.rms_position_mm[1],
                m.rms_position_mm[2],
                m.rms_joint_deg[0],
                m.rms_joint_deg[1],
                m.rms_joint_deg[2]
            );
            if let Some(c) = t.paper {
                let p = c.published;
                let _ = writeln!(
                    w,
                    "| | paper | {} | {} | {} | {} | {} | {} |",
                    p.rms_position_mm[0],
                    p.rms_position_mm[1],
                    p.rms_position_mm[2],
                    p.rms_joint_deg[0],
                    p.rms_joint_deg[1],
                    p.rms_joint_deg[2]
                );
                let (a, j) = (c.rms_position_ratio, c.rms_joint_ratio);
                let _ = writeln!(
                    w,
                    "| | ours/paper | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                    a[0], a[1], a[2], j[0], j[1], j[2]
                );
            }
            let _ = writeln!(
                w,
                "| | max error | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
                m.max_position_mm[0],
                m.max_position_mm[1],
                m.max_position_mm[2],
                m.max_joint_deg[0],
                m.max_joint_deg[1],
                m.max_joint_deg[2]
            );
        }
        if let Some(claim) = r.baseline_over_robust(kind) {
            let (ours_p, ours_j) = claim.ours;
            let _ = writeln!(
                w,
                "\nThe paper's claim is the ratio [2]/robust PID:\n\n\
                 | ratio [2]/robust | x | y | z | θ1 | θ2 | θ3 |\n|---|---|---|---|---|---|---|\n\
                 | ours | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                ours_p[0], ours_p[1], ours_p[2], ours_j[0], ours_j[1], ours_j[2]
            );
            if let Some((pp, pj)) = claim.paper {
                let _ = writeln!(
                    w,
                    "| paper | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                    pp[0], pp[1], pp[2], pj[0], pj[1], pj[2]
                );
                let dp = ratios(&ours_p, &pp);
                let dj = ratios(&ours_j, &pj);
                let _ = writeln!(
                    w,
                    "| ours/paper | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} |",
                    dp[0], dp[1], dp[2], dj[0], dj[1], dj[2]
                );
            }
        }
        let _ = writeln!(w);
    }
    if !r.compared_with_paper {
        let _ = writeln!(
            w,
            "The configuration changes the robot, the simulation or the robustness scenario, so the paper's\n\
             tables are not shown beside these runs.\n"
        );
    }
    let _ = writeln!(
        w,
        "Why our absolute values differ from the paper's and what was tried: `docs/tracking.md`.\n"
    );

    // Figures.
    let _ = writeln!(w, "## Figures and data\n");
    let captions = [
        (
            "fig05_convergence.svg",
            "Fig. 5: best feasible cost per generation, median and quartiles over seeds, per algorithm; the best known cost dashed.",
        ),
        (
            "fig06_bode.svg",
            "Fig. 6: Bode diagram of L = C(s)/s² for Eq. 32, [2], the best known and the tuned gains; ωcg and PM of Eq. 32 marked, spec (a) and (b) drawn.",
        ),
        (
            "fig07_complementary_sensitivity.svg",
            "Fig. 7: |T(jω)| with spec (d) drawn.",
        ),
        (
            "fig08_sensitivity.svg",
            "Fig. 8: |S(jω)| with spec (e) drawn.",
        ),
        (
            "fig09_desired_cartesian.svg",
            "Fig. 9: desired x, y, z (Table III, modified trapezoid).",
        ),
        ("fig10_desired_joint.svg", "Fig. 10: desired joint angles."),
        (
            "fig11_error_cartesian_nominal.svg",
            "Fig. 11: Cartesian tracking error, nominal (blue: robust PID, orange: [2]).",
        ),
        (
            "fig12_error_joint_nominal.svg",
            "Fig. 12: joint tracking error, nominal.",
        ),
        (
            "fig13_error_cartesian_robustness.svg",
            "Fig. 13: Cartesian tracking error, robustness scenario.",
        ),
        (
            "fig14_error_joint_robustness.svg",
            "Fig. 14: joint tracking error, robustness scenario.",
        ),
    ];
    for (file, caption) in captions {
        if files.iter().any(|f| f == file) {
            let _ = writeln!(w, "- [{file}]({file}) — {caption}");
        }
    }
    let csvs: Vec<&String> = files.iter().filter(|f| f.ends_with(".csv")).collect();
    let _ = writeln!(
        w,
        "\nCSV: {}.",
        csvs.iter()
            .map(|f| format!("[{f}]({f})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    o
}

/// Whether the report has a constraint of that kind and it is violated.
fn violated(r: &SpecReport, kind: ConstraintKind) -> bool {
    r.constraint(kind).is_some_and(|c| !c.satisfied())
}
