//! The compute floor of the plant: a plain, straightforward implementation of the plant's RK4
//! step, the same equations (1), (2), (4) as `quadtool_core::plant`, on fixed-size `[f64; N]`
//! arrays, with `J⁻¹` computed once, no FMI and no nalgebra. What one RK4 step of this
//! model costs on this machine when written the obvious way: the benchmark puts the plant
//! FMU's `fmi2DoStep` against it.
//!
//! State `s`: `x` (0..3), `v` (3..6), the attitude quaternion `(w, i, j, k)` (6..10), `ω`
//! (10..13). As in the model core, the quaternion is a plain 4-vector inside the step, its
//! rotation matrix is taken from the normalized value at each stage, and the result is
//! normalized at the end.

pub type State = [f64; 13];

/// Parameters and held inputs of one step.
#[derive(Clone, Copy, Debug)]
pub struct Plant {
    pub mass: f64,
    /// `J`, row-major.
    pub inertia: [[f64; 3]; 3],
    pub inverse_inertia: [[f64; 3]; 3],
    pub tool_offset: [f64; 3],
    pub gravity: f64,
    pub thrust: f64,
    pub torque: [f64; 3],
    pub contact_force: [f64; 3],
    pub contact_torque: [f64; 3],
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn mat_vec(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

fn mat_t_vec(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// The inverse of a 3×3 matrix by cofactors.
pub fn inverse(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c =
        |r0: usize, r1: usize, c0: usize, c1: usize| m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    let cof = [
        [c(1, 2, 1, 2), -c(1, 2, 0, 2), c(1, 2, 0, 1)],
        [-c(0, 2, 1, 2), c(0, 2, 0, 2), -c(0, 2, 0, 1)],
        [c(0, 1, 1, 2), -c(0, 1, 0, 2), c(0, 1, 0, 1)],
    ];
    let det = m[0][0] * cof[0][0] + m[0][1] * cof[0][1] + m[0][2] * cof[0][2];
    let mut inv = [[0.0; 3]; 3];
    for (r, row) in inv.iter_mut().enumerate() {
        for (c, value) in row.iter_mut().enumerate() {
            *value = cof[c][r] / det;
        }
    }
    inv
}

impl Plant {
    /// The paper's vehicle (m = 1 kg, J = diag(0.02, 0.02, 0.04), d = (0.3, 0, −0.2)) with
    /// the given inputs.
    pub fn new(
        thrust: f64,
        torque: [f64; 3],
        contact_force: [f64; 3],
        contact_torque: [f64; 3],
    ) -> Plant {
        let inertia = [[0.02, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.04]];
        Plant {
            mass: 1.0,
            inertia,
            inverse_inertia: inverse(&inertia),
            tool_offset: [0.3, 0.0, -0.2],
            gravity: 9.81,
            thrust,
            torque,
            contact_force,
            contact_torque,
        }
    }

    /// The right-hand side `ṡ = f(s)` with the inputs held.
    pub fn rate(&self, s: &State) -> State {
        let (qw, qx, qy, qz) = (s[6], s[7], s[8], s[9]);
        let w = [s[10], s[11], s[12]];
        // R of the normalized quaternion.
        let n = 1.0 / (qw * qw + qx * qx + qy * qy + qz * qz).sqrt();
        let (a, b, c, d) = (qw * n, qx * n, qy * n, qz * n);
        let r = [
            [
                1.0 - 2.0 * (c * c + d * d),
                2.0 * (b * c - a * d),
                2.0 * (b * d + a * c),
            ],
            [
                2.0 * (b * c + a * d),
                1.0 - 2.0 * (b * b + d * d),
                2.0 * (c * d - a * b),
            ],
            [
                2.0 * (b * d - a * c),
                2.0 * (c * d + a * b),
                1.0 - 2.0 * (b * b + c * c),
            ],
        ];
        // (1): m ẍ = −λ R e3 + m g e3 + f_e
        let f = self.contact_force;
        let acceleration = [
            (f[0] - self.thrust * r[0][2]) / self.mass,
            (f[1] - self.thrust * r[1][2]) / self.mass,
            (f[2] - self.thrust * r[2][2]) / self.mass + self.gravity,
        ];
        // (4): τ_c = d × Rᵀ f_e + Rᵀ τ_e
        let rt_f = mat_t_vec(&r, f);
        let rt_tau_e = mat_t_vec(&r, self.contact_torque);
        let dxf = cross(self.tool_offset, rt_f);
        // (2): J ẇ = τ + τ_c − w × J w
        let jw = mat_vec(&self.inertia, w);
        let wxjw = cross(w, jw);
        let net = [
            self.torque[0] + dxf[0] + rt_tau_e[0] - wxjw[0],
            self.torque[1] + dxf[1] + rt_tau_e[1] - wxjw[1],
            self.torque[2] + dxf[2] + rt_tau_e[2] - wxjw[2],
        ];
        let angular_acceleration = mat_vec(&self.inverse_inertia, net);
        // q̇ = ½ q ⊗ (0, w)
        let q_rate = [
            0.5 * (-qx * w[0] - qy * w[1] - qz * w[2]),
            0.5 * (qw * w[0] + qy * w[2] - qz * w[1]),
            0.5 * (qw * w[1] + qz * w[0] - qx * w[2]),
            0.5 * (qw * w[2] + qx * w[1] - qy * w[0]),
        ];
        [
            s[3],
            s[4],
            s[5],
            acceleration[0],
            acceleration[1],
            acceleration[2],
            q_rate[0],
            q_rate[1],
            q_rate[2],
            q_rate[3],
            angular_acceleration[0],
            angular_acceleration[1],
            angular_acceleration[2],
        ]
    }

    /// One classical RK4 step of length `h`, the quaternion normalized at the end.
    pub fn rk4_step(&self, s: &State, h: f64) -> State {
        let moved = |k: &State, by: f64| -> State {
            let mut out = *s;
            for (o, k) in out.iter_mut().zip(k) {
                *o += by * k;
            }
            out
        };
        let k1 = self.rate(s);
        let k2 = self.rate(&moved(&k1, 0.5 * h));
        let k3 = self.rate(&moved(&k2, 0.5 * h));
        let k4 = self.rate(&moved(&k3, h));
        let mut next = *s;
        for i in 0..13 {
            next[i] += h * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) / 6.0;
        }
        let n = 1.0
            / (next[6] * next[6] + next[7] * next[7] + next[8] * next[8] + next[9] * next[9])
                .sqrt();
        for q in &mut next[6..10] {
            *q *= n;
        }
        next
    }
}

/// At rest, level, `x = (0, 0, −1)`.
pub fn initial_state() -> State {
    let mut s = [0.0; 13];
    s[2] = -1.0;
    s[6] = 1.0;
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};
    use quadtool_core::plant::{self, PlantInputs, PlantParameters, PlantState};

    /// The floor integrates the model core's equations: over 1000 driven, tumbling steps the
    /// two agree to round-off.
    #[test]
    fn the_floor_is_the_model_cores_rk4_step() {
        let floor = Plant::new(
            12.0,
            [0.05, -0.03, 0.02],
            [1.0, -2.0, 0.5],
            [0.02, 0.01, -0.03],
        );
        let p = PlantParameters::default();
        let u = PlantInputs {
            thrust: floor.thrust,
            torque: Vector3::from(floor.torque),
            contact_force: Vector3::from(floor.contact_force),
            contact_torque: Vector3::from(floor.contact_torque),
            body_force: Vector3::zeros(),
        };
        let mut core = PlantState {
            angular_velocity: Vector3::new(1.0, -0.5, 0.8),
            ..PlantState::default()
        };
        let mut s = initial_state();
        s[10..13].copy_from_slice(&[1.0, -0.5, 0.8]);
        for _ in 0..1000 {
            core = plant::rk4_step(&p, &core, &u, 1e-3);
            s = floor.rk4_step(&s, 1e-3);
        }
        let q = core.attitude.into_inner();
        let core_s = [
            core.position.x,
            core.position.y,
            core.position.z,
            core.velocity.x,
            core.velocity.y,
            core.velocity.z,
            q.w,
            q.i,
            q.j,
            q.k,
            core.angular_velocity.x,
            core.angular_velocity.y,
            core.angular_velocity.z,
        ];
        for (i, (a, b)) in s.iter().zip(core_s).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "component {i}: {a} vs {b}"
            );
        }
        let inverse = inverse(&floor.inertia);
        let expected = Matrix3::from_diagonal(&Vector3::new(50.0, 50.0, 25.0));
        for r in 0..3 {
            for c in 0..3 {
                assert!((inverse[r][c] - expected[(r, c)]).abs() < 1e-12);
            }
        }
    }
}
