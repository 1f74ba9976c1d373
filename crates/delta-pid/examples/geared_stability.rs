//! Where the geared (backlash) loop of Eq. 32 loses stability with a computation delay or a
//! torque rate limit: every case runs the Table III trajectory once and prints how it ended
//! (`cargo run --release -p delta-pid --example geared_stability`). The numbers back the
//! "every effect" bench's settings (`benches/tracking.rs`) and `GearedJoint`'s docs.

use delta_pid::controllers::ParallelPid;
use delta_pid::simulation::{
    Controller, EncoderQuantisation, GearBacklash, GearedJoint, JointFriction, Scenario,
    StribeckFriction, TorqueRateLimit,
};

fn outcome(s: &Scenario, c: &Controller) -> String {
    match s.run(c) {
        Ok(r) => {
            let p = r.metrics.rms_position_mm;
            format!("completed, RMS {:.3}, {:.3}, {:.3} mm", p[0], p[1], p[2])
        }
        Err(e) => format!("FAILED: {e}"),
    }
}

/// Eq. 32's parallel gains with Kp, Ki, Kd scaled by `k` (Tf kept).
fn scaled(k: f64) -> Result<Controller, delta_pid::Error> {
    let g = Controller::RobustPid.gains();
    Ok(Controller::Parallel(ParallelPid::new(
        k * g.kp(),
        k * g.ki(),
        k * g.kd(),
        g.tf(),
    )?))
}

fn main() -> Result<(), delta_pid::Error> {
    let geared = |jm: f64| GearedJoint {
        gear: GearBacklash::ASSUMED_GEARHEAD,
        motor_inertia: jm,
    };
    let friction = Some(JointFriction::uniform(StribeckFriction::ASSUMED_SERVO));
    let nominal = Scenario::nominal();
    let robust = Scenario::robustness();
    println!("## one period of computation delay, nominal inputs");
    println!(
        "rigid, Eq. 32: {}",
        outcome(
            &nominal.clone().with_computation_delay(true),
            &Controller::RobustPid
        )
    );
    for jm in [0.01, 0.015, 0.02, 0.03, 0.05] {
        let s = nominal
            .clone()
            .with_backlash(Some(geared(jm)))
            .with_computation_delay(true);
        println!(
            "backlash Jm = {jm}, Eq. 32: {}",
            outcome(&s, &Controller::RobustPid)
        );
    }
    let elastic = GearedJoint {
        gear: GearBacklash::ASSUMED_GEARHEAD.with_width(0.0)?,
        motor_inertia: 0.01,
    };
    println!(
        "no play (elastic gear only), Jm = 0.01, Eq. 32: {}",
        outcome(
            &nominal
                .clone()
                .with_backlash(Some(elastic))
                .with_computation_delay(true),
            &Controller::RobustPid
        )
    );
    let s = nominal
        .clone()
        .with_backlash(Some(GearedJoint::ASSUMED))
        .with_computation_delay(true);
    for k in [1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4] {
        println!(
            "backlash Jm = 0.01, Eq. 32 x {k}: {}",
            outcome(&s, &scaled(k)?)
        );
    }
    println!(
        "backlash Jm = 0.01, ref. [2]: {}",
        outcome(&s, &Controller::AngelViola)
    );
    println!("## without delay (reference)");
    let s = nominal.clone().with_backlash(Some(GearedJoint::ASSUMED));
    for k in [1.0, 1.2, 1.5, 2.0] {
        println!(
            "backlash Jm = 0.01, Eq. 32 x {k}: {}",
            outcome(&s, &scaled(k)?)
        );
    }
    println!("## the torque's slew without a rate limit, Table VI inputs (max |dtau/dt|, N·m/s)");
    let geared_vi = robust
        .clone()
        .with_backlash(Some(GearedJoint::ASSUMED))
        .with_friction(friction);
    for (name, s) in [
        ("rigid", robust.clone()),
        ("backlash + friction", geared_vi),
    ] {
        let run = s.with_series(true).run(&Controller::RobustPid)?;
        let rows = run.series.as_ref().map_or(&[][..], |t| t.rows());
        let slew = rows
            .windows(2)
            .map(|w| (w[1].torque - w[0].torque).amax() / (w[1].time - w[0].time))
            .fold(0.0, f64::max);
        println!("{name}: {slew:.0}");
    }
    println!("## torque rate limit, Table VI inputs, backlash + friction");
    for rate in [2e3, 5e3, 1e4, 2e4, 5e4, 1e5] {
        let limit = Some(TorqueRateLimit::uniform(rate)?);
        let rigid = robust.clone().with_torque_rate_limit(limit);
        let s = robust
            .clone()
            .with_backlash(Some(GearedJoint::ASSUMED))
            .with_friction(friction)
            .with_torque_rate_limit(limit);
        println!(
            "{rate} N·m/s: rigid {} | geared {}",
            outcome(&rigid, &Controller::RobustPid),
            outcome(&s, &Controller::RobustPid)
        );
    }
    println!("## every effect (backlash, friction, 16-bit encoder, delay, rate limit), Table VI");
    let enc = Some(EncoderQuantisation::new(1 << 16)?);
    for (jm, k, rate) in [
        (0.01, 1.0, 1e5),
        (0.02, 1.0, 1e5),
        (0.03, 1.0, 1e5),
        (0.01, 0.7, 1e5),
        (0.01, 0.6, 2e4),
        (0.03, 1.0, 2e4),
    ] {
        let s = robust
            .clone()
            .with_backlash(Some(geared(jm)))
            .with_friction(friction)
            .with_encoder(enc)
            .with_computation_delay(true)
            .with_torque_rate_limit(Some(TorqueRateLimit::uniform(rate)?));
        println!(
            "Jm = {jm}, Eq. 32 x {k}, {rate} N·m/s: {}",
            outcome(&s, &scaled(k)?)
        );
    }
    Ok(())
}
