//! What a simulation returns: tracking metrics and the optional time series.

use std::io::Write;

use nalgebra::SVector;

/// RMS and maximum tracking errors over the samples of one run.
///
/// The task-space error is `Xd − X` per coordinate in **mm**; the joint error `qd − q` (true
/// coordinate, not the noisy measurement) per joint in **degrees**. RMS is `√(Σ e²/n)` over the
/// `samples` controller ticks of the reference (the metrics of Pak, Kong & Ri 2023, Tables IV and
/// VI; PAPER-NOTES point 17).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingMetrics<const N: usize, const D: usize> {
    /// RMS task-space error per coordinate (x, y, z for a 3-D task space), mm.
    pub rms_position_mm: [f64; D],
    /// RMS joint error per joint, degrees.
    pub rms_joint_deg: [f64; N],
    /// Maximum absolute task-space error per coordinate, mm.
    pub max_position_mm: [f64; D],
    /// Maximum absolute joint error per joint, degrees.
    pub max_joint_deg: [f64; N],
    /// Number of samples the statistics are over.
    pub samples: usize,
}

/// Running sums of [`TrackingMetrics`], in SI units until the end.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MetricsAccumulator<const N: usize, const D: usize> {
    sum_sq_position: SVector<f64, D>,
    sum_sq_joint: SVector<f64, N>,
    max_position: SVector<f64, D>,
    max_joint: SVector<f64, N>,
    samples: usize,
}

impl<const N: usize, const D: usize> Default for MetricsAccumulator<N, D> {
    fn default() -> Self {
        Self {
            sum_sq_position: SVector::zeros(),
            sum_sq_joint: SVector::zeros(),
            max_position: SVector::zeros(),
            max_joint: SVector::zeros(),
            samples: 0,
        }
    }
}

fn rms<const K: usize>(sum_sq: &SVector<f64, K>, n: f64, scale: f64) -> [f64; K] {
    core::array::from_fn(|i| (sum_sq[i] / n).sqrt() * scale)
}

fn scaled<const K: usize>(v: &SVector<f64, K>, scale: f64) -> [f64; K] {
    core::array::from_fn(|i| v[i] * scale)
}

impl<const N: usize, const D: usize> MetricsAccumulator<N, D> {
    #[inline]
    pub(crate) fn push(&mut self, position_error: &SVector<f64, D>, joint_error: &SVector<f64, N>) {
        self.sum_sq_position += position_error.component_mul(position_error);
        self.sum_sq_joint += joint_error.component_mul(joint_error);
        self.max_position = self.max_position.sup(&position_error.abs());
        self.max_joint = self.max_joint.sup(&joint_error.abs());
        self.samples += 1;
    }

    pub(crate) fn finish(&self) -> TrackingMetrics<N, D> {
        let n = self.samples.max(1) as f64;
        let deg = 180.0 / core::f64::consts::PI;
        TrackingMetrics {
            rms_position_mm: rms(&self.sum_sq_position, n, 1e3),
            rms_joint_deg: rms(&self.sum_sq_joint, n, deg),
            max_position_mm: scaled(&self.max_position, 1e3),
            max_joint_deg: scaled(&self.max_joint, deg),
            samples: self.samples,
        }
    }
}

/// One sample of the closed loop at a controller tick (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesRow<const N: usize, const D: usize> {
    /// Time t (s).
    pub time: f64,
    /// Desired joint coordinates qd (rad).
    pub theta_desired: SVector<f64, N>,
    /// True joint coordinates q of the plant (rad).
    pub theta: SVector<f64, N>,
    /// Joint error e = qd − q (rad), true coordinate.
    pub joint_error: SVector<f64, N>,
    /// Commanded torque τ (N·m) computed at this tick and held until the next (without the
    /// disturbance).
    pub torque: SVector<f64, N>,
    /// Desired task-space position Xd (m).
    pub position_desired: SVector<f64, D>,
    /// Actual task-space position X (m).
    pub position: SVector<f64, D>,
}

impl<const N: usize, const D: usize> SeriesRow<N, D> {
    /// Task-space error Xd − X (m).
    #[must_use]
    pub fn position_error(&self) -> SVector<f64, D> {
        self.position_desired - self.position
    }

    /// Writes the row as one CSV line (the columns of [`TimeSeries::csv_header`], Rust's
    /// shortest round-trip notation) to the caller's writer: what [`TimeSeries::write_csv`]
    /// writes per row, for a [`SeriesSink`] that writes the rows as they are produced.
    ///
    /// # Errors
    /// Whatever `out` reports.
    pub fn write_csv<W: Write>(&self, mut out: W) -> std::io::Result<()> {
        write!(out, "{}", self.time)?;
        for v in [
            &self.theta_desired,
            &self.theta,
            &self.joint_error,
            &self.torque,
        ] {
            for x in v.iter() {
                write!(out, ",{x}")?;
            }
        }
        for v in [&self.position_desired, &self.position] {
            for x in v.iter() {
                write!(out, ",{x}")?;
            }
        }
        writeln!(out)
    }
}

/// Where [`Simulation::run_streaming`](crate::Simulation::run_streaming) puts each
/// [`SeriesRow`] as it is produced, one per controller tick in time order, so that a run of any
/// length needs no series in memory (the metrics are accumulated on the fly). The library does
/// no I/O: the caller's sink writes, counts or keeps the rows.
///
/// Implemented by [`TimeSeries`] (keeps them), by `()` (drops them: metrics only) and by
/// `Option<S>` (`None` drops them).
///
/// ```
/// use robot_sim::{SeriesRow, SeriesSink};
/// /// Counts the rows and keeps the largest |e1|.
/// #[derive(Default)]
/// struct Peak { rows: usize, peak: f64 }
/// impl SeriesSink<1, 0> for Peak {
///     type Error = std::convert::Infallible;
///     fn push(&mut self, row: &SeriesRow<1, 0>) -> Result<(), Self::Error> {
///         self.rows += 1;
///         self.peak = self.peak.max(row.joint_error[0].abs());
///         Ok(())
///     }
/// }
/// ```
pub trait SeriesSink<const N: usize, const D: usize> {
    /// What a failed [`SeriesSink::push`] reports (the run stops with
    /// [`SimError::SinkFailed`](crate::SimError::SinkFailed)).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Takes the row of one tick.
    ///
    /// # Errors
    /// The sink's own (e.g. a full disk); the run stops there.
    fn push(&mut self, row: &SeriesRow<N, D>) -> Result<(), Self::Error>;
}

impl<const N: usize, const D: usize> SeriesSink<N, D> for () {
    type Error = core::convert::Infallible;
    #[inline]
    fn push(&mut self, _: &SeriesRow<N, D>) -> Result<(), Self::Error> {
        Ok(())
    }
}

impl<const N: usize, const D: usize> SeriesSink<N, D> for TimeSeries<N, D> {
    type Error = core::convert::Infallible;
    #[inline]
    fn push(&mut self, row: &SeriesRow<N, D>) -> Result<(), Self::Error> {
        self.rows.push(*row);
        Ok(())
    }
}

impl<S: SeriesSink<N, D>, const N: usize, const D: usize> SeriesSink<N, D> for Option<S> {
    type Error = S::Error;
    #[inline]
    fn push(&mut self, row: &SeriesRow<N, D>) -> Result<(), Self::Error> {
        match self {
            Some(s) => s.push(row),
            None => Ok(()),
        }
    }
}

impl<S: SeriesSink<N, D> + ?Sized, const N: usize, const D: usize> SeriesSink<N, D> for &mut S {
    type Error = S::Error;
    #[inline]
    fn push(&mut self, row: &SeriesRow<N, D>) -> Result<(), Self::Error> {
        (**self).push(row)
    }
}

/// The time series of a run, one [`SeriesRow`] per controller tick.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries<const N: usize, const D: usize> {
    rows: Vec<SeriesRow<N, D>>,
}

impl<const N: usize, const D: usize> Default for TimeSeries<N, D> {
    fn default() -> Self {
        Self { rows: Vec::new() }
    }
}

impl<const N: usize, const D: usize> TimeSeries<N, D> {
    pub(crate) fn with_capacity(capacity: usize) -> Self {
        Self {
            rows: Vec::with_capacity(capacity),
        }
    }

    /// The rows, in time order.
    #[must_use]
    pub fn rows(&self) -> &[SeriesRow<N, D>] {
        &self.rows
    }

    /// Number of rows.
    #[must_use]
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no rows.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The CSV header of [`TimeSeries::write_csv`], names with units: `t_s`, then per joint
    /// `theta_d{i}_rad`, `theta{i}_rad`, `e{i}_rad`, `tau{i}_Nm` (1-based), then the task
    /// coordinates desired and actual, named `x`, `y`, `z` for up to three
    /// (`xd_m, yd_m, zd_m, x_m, y_m, z_m`) and `p1`, `p2`, … beyond.
    ///
    /// ```
    /// let h = robot_sim::TimeSeries::<1, 2>::csv_header();
    /// assert_eq!(h, "t_s,theta_d1_rad,theta1_rad,e1_rad,tau1_Nm,xd_m,yd_m,x_m,y_m");
    /// ```
    #[must_use]
    pub fn csv_header() -> String {
        let mut h = String::from("t_s");
        for (name, unit) in [
            ("theta_d", "rad"),
            ("theta", "rad"),
            ("e", "rad"),
            ("tau", "Nm"),
        ] {
            for i in 1..=N {
                h.push_str(&format!(",{name}{i}_{unit}"));
            }
        }
        let axis = |i: usize| {
            if D <= 3 {
                ["x", "y", "z"][i].to_owned()
            } else {
                format!("p{}", i + 1)
            }
        };
        for suffix in ["d", ""] {
            for i in 0..D {
                h.push_str(&format!(",{}{suffix}_m", axis(i)));
            }
        }
        h
    }

    /// Writes the series as CSV to the caller's writer: the [`TimeSeries::csv_header`] line, then
    /// one line per row; numbers in Rust's shortest round-trip notation (parsing them back gives
    /// the same bits). The library opens no file: the caller chooses the sink (a file, a buffer,
    /// a socket).
    ///
    /// # Errors
    /// Whatever `out` reports.
    pub fn write_csv<W: Write>(&self, mut out: W) -> std::io::Result<()> {
        writeln!(out, "{}", Self::csv_header())?;
        for r in &self.rows {
            r.write_csv(&mut out)?;
        }
        out.flush()
    }
}

/// The outcome of one closed-loop run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationResult<const N: usize, const D: usize> {
    /// RMS and maximum errors.
    pub metrics: TrackingMetrics<N, D>,
    /// The time series, if recording was on.
    pub series: Option<TimeSeries<N, D>>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Vector3;

    #[test]
    fn metrics_are_rms_and_max_in_mm_and_degrees() {
        let mut acc = MetricsAccumulator::<3, 3>::default();
        acc.push(
            &Vector3::new(1e-3, -2e-3, 0.0),
            &Vector3::new(0.01, 0.0, -0.02),
        );
        acc.push(
            &Vector3::new(-3e-3, 2e-3, 0.0),
            &Vector3::new(-0.01, 0.0, 0.0),
        );
        let m = acc.finish();
        assert_eq!(m.samples, 2);
        assert_relative_eq!(m.rms_position_mm[0], 5.0_f64.sqrt(), epsilon = 1e-12);
        assert_relative_eq!(m.rms_position_mm[1], 2.0, epsilon = 1e-12);
        assert_relative_eq!(m.max_position_mm[0], 3.0, epsilon = 1e-12);
        assert_relative_eq!(m.rms_joint_deg[0], 0.01_f64.to_degrees(), epsilon = 1e-12);
        assert_relative_eq!(m.max_joint_deg[2], 0.02_f64.to_degrees(), epsilon = 1e-12);
        assert_relative_eq!(
            m.rms_joint_deg[2],
            (0.0002_f64).sqrt().to_degrees(),
            epsilon = 1e-12
        );
    }

    #[test]
    fn csv_round_trips() {
        let mut s = TimeSeries::<3, 3>::with_capacity(2);
        let v = Vector3::new(0.1, -0.2, 1.0 / 3.0);
        s.push(&SeriesRow {
            time: 0.001,
            theta_desired: v,
            theta: v * 2.0,
            joint_error: -v,
            torque: v * 3.0,
            position_desired: v * 4.0,
            position: v * 5.0,
        })
        .unwrap();
        let mut buf = Vec::new();
        s.write_csv(&mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let mut lines = text.lines();
        let header = TimeSeries::<3, 3>::csv_header();
        assert_eq!(lines.next().unwrap(), header);
        // The column format of the Delta robot's series (N = 3 joints, 3-D task space).
        assert_eq!(
            header,
            "t_s,theta_d1_rad,theta_d2_rad,theta_d3_rad,theta1_rad,theta2_rad,theta3_rad,\
e1_rad,e2_rad,e3_rad,tau1_Nm,tau2_Nm,tau3_Nm,xd_m,yd_m,zd_m,x_m,y_m,z_m"
        );
        let values: Vec<f64> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(values.len(), header.split(',').count());
        // Shortest round-trip notation: the same bits come back.
        assert_eq!(values[0].to_bits(), 0.001_f64.to_bits());
        assert_eq!(values[3].to_bits(), v[2].to_bits());
        assert_eq!(values[18].to_bits(), (v[2] * 5.0).to_bits());
        assert!(lines.next().is_none());
        // Beyond three task coordinates the names are numbered; no task space, no columns.
        assert!(TimeSeries::<1, 4>::csv_header().ends_with("p4d_m,p1_m,p2_m,p3_m,p4_m"));
        assert_eq!(
            TimeSeries::<1, 0>::csv_header(),
            "t_s,theta_d1_rad,theta1_rad,e1_rad,tau1_Nm"
        );
    }
}
