//! The vehicle plant: body, wheels, tires and road loads.
//!
//! ERS body equations. With p_x = m·v_x + m_s·h·φ·r, p_y = m·v_y − m_s·h·p,
//! the kinetic energy T = ½m(v_x² + v_y²) + m_s·h·φ·r·v_x − m_s·h·v_y·p +
//! ½I_zz·r² + ½I_xx·p² − I_xz·p·r + Σ½I_w·ω² and the roll potential
//! V = ½(K − m_s·g·h)·φ², Lagrange's equations in the yawing frame are
//!
//!   m·v̇_x + m_s·h·(φ·ṙ + 2·r·p) − m·r·v_y = ΣF_x                 (eqs. 3.6, 3.10)
//!   m·(v̇_y + r·v_x) − m_s·h·ṗ + m_s·h·φ·r² = ΣF_y                (eqs. 3.7, 3.11)
//!   I_zz·ṙ − I_xz·ṗ + m_s·h·φ·(v̇_x − r·v_y) = ΣM_z                 (eqs. 3.8, 3.12)
//!   I_xx·ṗ − I_xz·ṙ − m_s·h·(v̇_y + r·v_x) = (m_s·g·h − K)·φ − C·p    (eqs. 3.9, 3.13)
//!
//! solved each evaluation as a 4×4 linear system in (v̇_x, v̇_y, ṙ, ṗ); the
//! exact form is in [`VehiclePlant::body_accelerations`]. The thesis's
//! printed equations carry typos (3.6 and 3.10 both read ΣF_x); this form
//! conserves T + V exactly when no force does work, which the tests check.
//!
//! Wheels (eq. 3.2): I_w·ω̇ = T_drive − r·F_x − M_rr − T_brake·sgn ω. A
//! braked wheel that reaches ω = 0 is held there while the brake can hold
//! it; the hold is a discrete state switched between steps (see
//! [`OdeSystem::after_step`]), so no step straddles the switch.
//!
//! Loads: static axle loads, longitudinal transfer m·h_cg·a_x/L, and per
//! axle lateral transfer (K_axle·φ + C_axle·p + m_s,axle·a_y·h_rc +
//! m_u,axle·a_y·r)/t, with a_x, a_y lagged by a first-order filter.

use super::corner::{corner, wheel_spin_rate_radps2, wheel_torque_power_w, Corner, CornerInputs};
use super::params::ChassisParams;
use super::road_loads::aero_drag_force_n;
use super::state::{StateIndex as S, STATE_DIMENSION};
use crate::solver::OdeSystem;
use crate::tire::TireParams;
use crate::units::GRAVITY_MPS2;

/// Which body model the plant integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleModel {
    /// The 5-mass longitudinal model: no lateral, yaw or roll motion.
    Longitudinal,
    /// The 8-DOF equivalent-roll-stiffness model.
    Ers,
}

impl VehicleModel {
    /// The model's name as scenarios and the command line spell it.
    pub fn name(self) -> &'static str {
        match self {
            VehicleModel::Longitudinal => "longitudinal",
            VehicleModel::Ers => "ers",
        }
    }
}

/// Commands held between control ticks.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelCommand {
    /// Road-wheel steer angle of both front wheels, rad, positive left.
    pub steer_angle_rad: f64,
    /// Drive torque at each wheel, N·m, positive driving forward.
    pub drive_torque_nm: [f64; 4],
    /// Brake torque capacity at each wheel, N·m, ≥ 0.
    pub brake_torque_nm: [f64; 4],
    /// Inertia of the driveline that turns with each wheel, reflected to
    /// it (J·i² of engine, converter and gears), kg·m², ≥ 0. It adds to the
    /// wheel's own, so the coupling is exact rather than lagged a tick.
    pub driveline_inertia_kgm2: [f64; 4],
}

/// Everything one evaluation computes, for the rates and for recording.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Evaluation {
    pub load_n: [f64; 4],
    /// Tire forces in each wheel's frame, N.
    pub longitudinal_force_n: [f64; 4],
    pub lateral_force_n: [f64; 4],
    pub slip_angle_rad: [f64; 4],
    /// Torque on each wheel other than its brake: drive less tire and
    /// rolling resistance, N·m.
    pub wheel_torque_nm: [f64; 4],
    /// Body-frame acceleration of the CG, m/s².
    pub acceleration_x_mps2: f64,
    pub acceleration_y_mps2: f64,
    /// Power dissipated in tire slip, W (≥ 0 for a passive tire).
    pub tire_slip_power_w: f64,
}

/// The plant: chassis, tires, commands and road grade.
#[derive(Debug, Clone)]
pub struct VehiclePlant {
    pub chassis: ChassisParams,
    pub tire: TireParams,
    pub model: VehicleModel,
    pub command: WheelCommand,
    grade: RoadGrade,
}

/// The road's grade, with its angle's sine and cosine worked out when it is
/// set (once a control tick) rather than in every right-hand side.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RoadGrade {
    /// Rise over run, positive uphill.
    fraction: f64,
    sin: f64,
    cos: f64,
}

impl RoadGrade {
    fn new(fraction: f64) -> Self {
        let (sin, cos) = crate::units::grade_angle_sin_cos(fraction);
        RoadGrade { fraction, sin, cos }
    }
}

impl VehiclePlant {
    /// A plant at rest with no commands.
    pub fn new(chassis: ChassisParams, tire: TireParams, model: VehicleModel) -> Self {
        VehiclePlant { chassis, tire, model, command: WheelCommand::default(), grade: RoadGrade::new(0.0) }
    }

    /// Road grade as a fraction, positive uphill.
    pub fn grade_fraction(&self) -> f64 {
        self.grade.fraction
    }

    pub fn set_grade_fraction(&mut self, fraction: f64) {
        if fraction != self.grade.fraction {
            self.grade = RoadGrade::new(fraction);
        }
    }

    /// A state moving straight ahead at `speed_mps` with wheels rolling
    /// freely.
    pub fn initial_state(&self, speed_mps: f64) -> [f64; STATE_DIMENSION] {
        let mut state = [0.0; STATE_DIMENSION];
        state[S::SPEED_X] = speed_mps;
        for wheel in 0..4 {
            state[S::WHEEL_SPEED + wheel] = speed_mps / self.chassis.rolling_radius_m;
            // Rolling forward, or at rest ready to roll: the brake acts backward.
            state[S::BRAKE_MODE + wheel] = if speed_mps < 0.0 { -1.0 } else { 1.0 };
        }
        state
    }

    /// Kinetic plus roll potential energy of a state, J: the T + V the ERS
    /// equations conserve.
    pub fn mechanical_energy_j(&self, state: &[f64]) -> f64 {
        let c = &self.chassis;
        let (vx, vy, r, roll, p) =
            (state[S::SPEED_X], state[S::SPEED_Y], state[S::YAW_RATE], state[S::ROLL], state[S::ROLL_RATE]);
        let coupling = c.sprung_mass_kg * c.roll_axis_to_cg_m;
        let wheels: f64 = (0..4)
            .map(|wheel| {
                let inertia = c.wheel_inertia_kgm2 + self.command.driveline_inertia_kgm2[wheel];
                0.5 * inertia * state[S::WHEEL_SPEED + wheel].powi(2)
            })
            .sum();
        let kinetic = 0.5 * c.mass_kg * (vx * vx + vy * vy) + coupling * roll * r * vx - coupling * vy * p
            + 0.5 * c.yaw_inertia_kgm2 * r * r
            + 0.5 * c.roll_inertia_kgm2 * p * p
            - c.roll_yaw_product_of_inertia_kgm2 * p * r
            + wheels;
        let potential = 0.5 * (c.roll_stiffness_nm_per_rad() - coupling * GRAVITY_MPS2) * roll * roll;
        kinetic + potential
    }

    /// Net energy that has left the body and wheels since the start, J:
    /// tire slip and roll damping, less the work of wheel torques and road
    /// loads. T + V at time t equals its start value less this.
    pub fn dissipated_energy_j(&self, state: &[f64]) -> f64 {
        state[S::TIRE_SLIP_ENERGY] + state[S::ROLL_DAMPING_ENERGY]
            - state[S::WHEEL_TORQUE_WORK]
            - state[S::ROAD_LOAD_WORK]
    }

    /// Normal loads from static weight and lagged load transfer, N.
    fn loads(&self, state: &[f64]) -> [f64; 4] {
        let c = &self.chassis;
        let wheelbase = c.wheelbase_m();
        let weight = c.mass_kg * GRAVITY_MPS2 * self.grade.cos;
        let front_axle = weight * c.cg_to_rear_axle_m / wheelbase;
        let rear_axle = weight * c.cg_to_front_axle_m / wheelbase;
        // Pitch balance about the contact patches (Gillespie 1992, eq. 2-5,
        // with the drag taken at the CG's height): the tires' net force
        // m·a_x − F_aero − F_grade acts at the ground, the inertia, drag and
        // grade at the CG, so h/L of it moves to the rear (D38).
        let ax = state[S::FILTERED_ACCELERATION_X];
        let aero = aero_drag_force_n(c.air_density_kgpm3, c.drag_area_m2, state[S::SPEED_X]);
        let grade = -c.mass_kg * GRAVITY_MPS2 * self.grade.sin;
        let longitudinal_transfer = (c.mass_kg * ax - aero - grade) * (c.cg_height_m / wheelbase);
        let (front_lateral, rear_lateral) = match self.model {
            VehicleModel::Longitudinal => (0.0, 0.0),
            VehicleModel::Ers => {
                let ay = state[S::FILTERED_ACCELERATION_Y];
                let (roll, roll_rate) = (state[S::ROLL], state[S::ROLL_RATE]);
                let roll_centre = c.roll_axis_height_m();
                let sprung_front = c.sprung_mass_kg * c.cg_to_rear_axle_m / wheelbase;
                let sprung_rear = c.sprung_mass_kg * c.cg_to_front_axle_m / wheelbase;
                let front = (c.roll_stiffness_front_nm_per_rad * roll
                    + c.roll_damping_front_nms_per_rad * roll_rate
                    + sprung_front * ay * roll_centre
                    + c.unsprung_mass_front_kg * ay * c.rolling_radius_m)
                    / c.track_width_front_m;
                let rear = (c.roll_stiffness_rear_nm_per_rad * roll
                    + c.roll_damping_rear_nms_per_rad * roll_rate
                    + sprung_rear * ay * roll_centre
                    + c.unsprung_mass_rear_kg * ay * c.rolling_radius_m)
                    / c.track_width_rear_m;
                (front, rear)
            }
        };
        // A positive a_y (left turn) moves load to the right wheels.
        let front_each = 0.5 * (front_axle - longitudinal_transfer);
        let rear_each = 0.5 * (rear_axle + longitudinal_transfer);
        [
            (front_each - front_lateral).max(0.0),
            (front_each + front_lateral).max(0.0),
            (rear_each - rear_lateral).max(0.0),
            (rear_each + rear_lateral).max(0.0),
        ]
    }

    /// Solves the ERS body equations for (v̇_x, v̇_y, ṙ, ṗ).
    fn body_accelerations(&self, state: &[f64], force_x: f64, force_y: f64, moment_z: f64) -> [f64; 4] {
        let c = &self.chassis;
        let (vx, vy, r, roll, p) =
            (state[S::SPEED_X], state[S::SPEED_Y], state[S::YAW_RATE], state[S::ROLL], state[S::ROLL_RATE]);
        let m = c.mass_kg;
        let coupling = c.sprung_mass_kg * c.roll_axis_to_cg_m;
        let momentum_x = m * vx + coupling * roll * r;
        let momentum_y = m * vy - coupling * p;
        let roll_moment = (coupling * GRAVITY_MPS2 - c.roll_stiffness_nm_per_rad()) * roll
            - (c.roll_damping_front_nms_per_rad + c.roll_damping_rear_nms_per_rad) * p;
        let right = [
            force_x + r * momentum_y - coupling * p * r,
            force_y - r * momentum_x,
            moment_z - vx * momentum_y + vy * momentum_x - coupling * p * vx,
            roll_moment + coupling * r * vx,
        ];
        let mass = BodyMass {
            mass_kg: m,
            yaw_coupling_kgm: coupling * roll,
            roll_coupling_kgm: coupling,
            yaw_inertia_kgm2: c.yaw_inertia_kgm2,
            roll_inertia_kgm2: c.roll_inertia_kgm2,
            product_of_inertia_kgm2: c.roll_yaw_product_of_inertia_kgm2,
        };
        mass.solve(right)
    }

    /// Computes the rates into `rates` and returns the evaluation.
    pub fn evaluate(&self, state: &[f64], rates: &mut [f64]) -> Evaluation {
        let mut evaluation = Evaluation::default();
        self.evaluate_into(state, rates, &mut evaluation);
        evaluation
    }

    /// Computes the rates into `rates`, and shows `observer` the loads,
    /// tire forces and accelerations they come from: an [`Evaluation`]
    /// keeps them, `()` (the integrator's right-hand side) does not, so
    /// that none of them is stored there.
    fn evaluate_into<O: EvaluationObserver>(&self, state: &[f64], rates: &mut [f64], observer: &mut O) {
        // One length check here, so that the constant indices below need none.
        let (state, rates) = (&state[..STATE_DIMENSION], &mut rates[..STATE_DIMENSION]);
        let c = &self.chassis;
        let tire = &self.tire;
        let lateral = self.model == VehicleModel::Ers;
        let (vx, vy, r) = if lateral {
            (state[S::SPEED_X], state[S::SPEED_Y], state[S::YAW_RATE])
        } else {
            (state[S::SPEED_X], 0.0, 0.0)
        };
        let loads = self.loads(state);
        let positions = c.corner_positions_m();
        let steer = if lateral { self.command.steer_angle_rad } else { 0.0 };
        observer.loads(&loads);
        let (mut force_x, mut force_y, mut moment_z) = (0.0, 0.0, 0.0);
        let (mut slip_power, mut torque_power, mut road_power) = (0.0, 0.0, 0.0);
        // The front wheels steer together, the rear not at all: sin 0 and
        // cos 0 are exactly 0 and 1, so that steering straight needs no call.
        let front_steer = if steer == 0.0 { (steer, 1.0) } else { steer.sin_cos() };
        let body = BodyMotion { speed_x_mps: vx, speed_y_mps: vy, yaw_rate_radps: r, front_steer, lateral };
        let mut add = |wheel: usize, result: &Corner| {
            let (x, y) = positions[wheel];
            let (sin, cos) = body.steer(wheel);
            let body_x = result.longitudinal_n * cos - result.lateral_n * sin;
            let body_y = result.longitudinal_n * sin + result.lateral_n * cos;
            force_x += body_x;
            force_y += body_y;
            moment_z += x * body_y - y * body_x;
            slip_power += result.slip_power_w;
            torque_power += result.torque_power_w;
            road_power -= result.rolling_power_w;
            rates[S::BRAKE_MODE + wheel] = 0.0;
            rates[S::WHEEL_SPEED + wheel] = result.wheel_speed_rate_radps2;
            rates[S::SLIP_RATIO + wheel] = result.slip_ratio_rate_per_s;
            rates[S::SLIP_ANGLE_STATE + wheel] = result.slip_angle_state_rate_per_s;
            observer.corner(wheel, result);
        };
        // Axle by axle, left wheel first: a right wheel whose inputs are its
        // left's to the bit (straight ahead, both alike) takes the left's
        // corner as it is, by reference rather than copied.
        for left_wheel in [0, 2] {
            let left_inputs = self.corner_inputs(state, &loads, &positions, &body, left_wheel);
            let left = corner(c, tire, &left_inputs);
            add(left_wheel, &left);
            let right_inputs = self.corner_inputs(state, &loads, &positions, &body, left_wheel + 1);
            if right_inputs.same_bits(&left_inputs) {
                add(left_wheel + 1, &left);
            } else {
                add(left_wheel + 1, &corner(c, tire, &right_inputs));
            }
        }
        let aero = aero_drag_force_n(c.air_density_kgpm3, c.drag_area_m2, vx);
        let grade = -c.mass_kg * GRAVITY_MPS2 * self.grade.sin;
        force_x += aero + grade;
        road_power += (aero + grade) * vx;
        let heading = state[S::HEADING];
        // Heading straight down the x axis (every drive cycle) needs no call.
        let (sin_heading, cos_heading) = if heading == 0.0 { (heading, 1.0) } else { heading.sin_cos() };
        rates[S::POSITION_X] = vx * cos_heading - vy * sin_heading;
        rates[S::POSITION_Y] = vx * sin_heading + vy * cos_heading;
        let (acceleration_x, acceleration_y) = if lateral {
            let [ax, ay, yaw, roll] = self.body_accelerations(state, force_x, force_y, moment_z);
            rates[S::HEADING] = r;
            rates[S::SPEED_X] = ax;
            rates[S::SPEED_Y] = ay;
            rates[S::YAW_RATE] = yaw;
            rates[S::ROLL] = state[S::ROLL_RATE];
            rates[S::ROLL_RATE] = roll;
            (ax - r * vy, ay + r * vx)
        } else {
            let ax = force_x * (1.0 / c.mass_kg);
            rates[S::HEADING] = 0.0;
            rates[S::SPEED_X] = ax;
            for index in [S::SPEED_Y, S::YAW_RATE, S::ROLL, S::ROLL_RATE] {
                rates[index] = 0.0;
            }
            (ax, 0.0)
        };
        let lag = c.load_transfer_time_constant_s;
        rates[S::FILTERED_ACCELERATION_X] = (acceleration_x - state[S::FILTERED_ACCELERATION_X]) * (1.0 / lag);
        rates[S::FILTERED_ACCELERATION_Y] = (acceleration_y - state[S::FILTERED_ACCELERATION_Y]) * (1.0 / lag);
        let roll_damping = c.roll_damping_front_nms_per_rad + c.roll_damping_rear_nms_per_rad;
        rates[S::TIRE_SLIP_ENERGY] = slip_power;
        rates[S::WHEEL_TORQUE_WORK] = torque_power;
        rates[S::ROAD_LOAD_WORK] = road_power;
        rates[S::ROLL_DAMPING_ENERGY] = if lateral { roll_damping * state[S::ROLL_RATE].powi(2) } else { 0.0 };
        observer.body(acceleration_x, acceleration_y, slip_power);
    }
}

/// What sees an evaluation's intermediate values (rapier's injected
/// observers): wheels ordered front left, front right, rear left, rear right.
trait EvaluationObserver {
    fn loads(&mut self, load_n: &[f64; 4]);
    fn corner(&mut self, wheel: usize, corner: &Corner);
    fn body(&mut self, acceleration_x_mps2: f64, acceleration_y_mps2: f64, tire_slip_power_w: f64);
}

impl EvaluationObserver for Evaluation {
    fn loads(&mut self, load_n: &[f64; 4]) {
        self.load_n = *load_n;
    }

    fn corner(&mut self, wheel: usize, corner: &Corner) {
        self.wheel_torque_nm[wheel] = corner.wheel_torque_nm;
        self.longitudinal_force_n[wheel] = corner.longitudinal_n;
        self.lateral_force_n[wheel] = corner.lateral_n;
        self.slip_angle_rad[wheel] = corner.slip_angle_rad;
    }

    fn body(&mut self, acceleration_x_mps2: f64, acceleration_y_mps2: f64, tire_slip_power_w: f64) {
        self.acceleration_x_mps2 = acceleration_x_mps2;
        self.acceleration_y_mps2 = acceleration_y_mps2;
        self.tire_slip_power_w = tire_slip_power_w;
    }
}

/// The right-hand side's observer: it keeps nothing.
impl EvaluationObserver for () {
    fn loads(&mut self, _load_n: &[f64; 4]) {}
    fn corner(&mut self, _wheel: usize, _corner: &Corner) {}
    fn body(&mut self, _acceleration_x_mps2: f64, _acceleration_y_mps2: f64, _tire_slip_power_w: f64) {}
}

/// The body's motion as a corner sees it.
struct BodyMotion {
    speed_x_mps: f64,
    speed_y_mps: f64,
    yaw_rate_radps: f64,
    /// sin and cos of the front wheels' steer.
    front_steer: (f64, f64),
    lateral: bool,
}

impl BodyMotion {
    /// sin and cos of `wheel`'s steer: the front wheels steer together,
    /// the rear not at all.
    #[inline(always)]
    fn steer(&self, wheel: usize) -> (f64, f64) {
        if wheel < 2 {
            self.front_steer
        } else {
            (0.0, 1.0)
        }
    }
}

impl VehiclePlant {
    /// What `wheel`'s corner reads: its load, its states, the contact
    /// point's speed in the wheel's frame, and its commands.
    #[inline(always)]
    fn corner_inputs(
        &self,
        state: &[f64],
        loads: &[f64; 4],
        positions: &[(f64, f64); 4],
        body: &BodyMotion,
        wheel: usize,
    ) -> CornerInputs {
        let (x, y) = positions[wheel];
        let (sin, cos) = body.steer(wheel);
        let (contact_x, contact_y) =
            (body.speed_x_mps - body.yaw_rate_radps * y, body.speed_y_mps + body.yaw_rate_radps * x);
        let lateral = body.lateral;
        CornerInputs {
            load_n: loads[wheel],
            wheel_speed_radps: state[S::WHEEL_SPEED + wheel],
            slip_ratio: state[S::SLIP_RATIO + wheel],
            slip_angle_state: if lateral { state[S::SLIP_ANGLE_STATE + wheel] } else { 0.0 },
            brake_mode: state[S::BRAKE_MODE + wheel],
            along_mps: contact_x * cos + contact_y * sin,
            across_mps: -contact_x * sin + contact_y * cos,
            drive_torque_nm: self.command.drive_torque_nm[wheel],
            brake_torque_nm: self.command.brake_torque_nm[wheel],
            inertia_kgm2: self.wheel_inertia_kgm2(&self.command, wheel),
            lateral,
        }
    }

    /// The inertia turning with `wheel` under `command`: its own and the
    /// driveline's reflected to it, kg·m².
    fn wheel_inertia_kgm2(&self, command: &WheelCommand, wheel: usize) -> f64 {
        self.chassis.wheel_inertia_kgm2 + command.driveline_inertia_kgm2[wheel]
    }
}

/// What the plant holds between ticks: the wheel commands and the grade.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantInputs {
    pub command: WheelCommand,
    pub grade_fraction: f64,
}

impl OdeSystem for VehiclePlant {
    type Inputs = PlantInputs;

    fn dimension(&self) -> usize {
        STATE_DIMENSION
    }

    fn inputs(&self) -> PlantInputs {
        PlantInputs { command: self.command, grade_fraction: self.grade.fraction }
    }

    fn derivatives(&self, _time_s: f64, state: &[f64], rates: &mut [f64]) {
        self.evaluate_into(state, rates, &mut ());
    }

    /// With the steer and the grade unchanged, the tires, loads and body
    /// rates depend on the state alone: only the wheels' spin rates and the
    /// wheel-torque work see the new drive, brake and driveline inertia.
    /// A spinning wheel's rate was (T − T_b·mode)/J, T the drive less the
    /// tire's and rolling torques, so T follows from it and the old
    /// commands; a held wheel's rate stays 0.
    fn rederive(&self, _time_s: f64, state: &[f64], rates: &mut [f64], before: &PlantInputs) {
        let (then, now) = (&before.command, &self.command);
        let same_road = then.steer_angle_rad.to_bits() == now.steer_angle_rad.to_bits()
            && before.grade_fraction.to_bits() == self.grade.fraction.to_bits();
        if !same_road {
            self.evaluate_into(state, rates, &mut ());
            return;
        }
        let (state, rates) = (&state[..STATE_DIMENSION], &mut rates[..STATE_DIMENSION]);
        let mut torque_power = 0.0;
        for wheel in 0..4 {
            let (omega, mode) = (state[S::WHEEL_SPEED + wheel], state[S::BRAKE_MODE + wheel]);
            let (drive, brake) = (now.drive_torque_nm[wheel], now.brake_torque_nm[wheel]);
            if mode != 0.0 {
                // The inverse of wheel_spin_rate_radps2 under the old commands.
                let other_then = rates[S::WHEEL_SPEED + wheel] * self.wheel_inertia_kgm2(then, wheel)
                    + then.brake_torque_nm[wheel] * mode;
                let other = other_then - then.drive_torque_nm[wheel] + drive;
                rates[S::WHEEL_SPEED + wheel] =
                    wheel_spin_rate_radps2(other, brake, self.wheel_inertia_kgm2(now, wheel), mode);
            }
            torque_power += wheel_torque_power_w(omega, drive, brake, mode);
        }
        rates[S::WHEEL_TORQUE_WORK] = torque_power;
    }

    /// Updates each wheel's brake mode between steps. A spinning wheel whose
    /// spin reached or crossed zero stopped within the step: it is held at
    /// exactly zero if its brake can hold it, else it spins on the other way.
    /// A held wheel is released, in the direction of the torque on it, when
    /// that torque exceeds what its brake can hold.
    fn after_step(&self, _previous: &[f64], state: &mut [f64]) -> bool {
        // Only a held wheel or one whose spin reached zero needs the torques:
        // most steps need neither and skip the extra evaluation.
        let needs_torque = (0..4).any(|wheel| {
            let mode = state[S::BRAKE_MODE + wheel];
            mode == 0.0 || state[S::WHEEL_SPEED + wheel] * mode <= 0.0
        });
        if !needs_torque {
            return false;
        }
        let mut rates = [0.0; STATE_DIMENSION];
        let evaluation = self.evaluate(state, &mut rates);
        let mut changed = false;
        for wheel in 0..4 {
            let (speed, mode) = (S::WHEEL_SPEED + wheel, S::BRAKE_MODE + wheel);
            let brake = self.command.brake_torque_nm[wheel];
            let torque = evaluation.wheel_torque_nm[wheel];
            if state[mode] == 0.0 {
                if torque.abs() > brake {
                    state[mode] = torque.signum();
                    changed = true;
                }
            } else if state[speed] * state[mode] <= 0.0 {
                state[speed] = 0.0;
                state[mode] = if torque.abs() <= brake { 0.0 } else { torque.signum() };
                changed = true;
            }
        }
        changed
    }
}

/// The ERS mass matrix in (v̇_x, v̇_y, ṙ, ṗ):
///
///   | m      0      a      0    |      a = m_s·h·φ (yaw coupling)
///   | 0      m      0     −c    |      c = m_s·h   (roll coupling)
///   | a      0      I_zz  −I_xz |
///   | 0     −c     −I_xz   I_xx |
///
/// symmetric and positive definite (it is the kinetic energy's Hessian).
#[derive(Debug, Clone, Copy, PartialEq)]
struct BodyMass {
    mass_kg: f64,
    yaw_coupling_kgm: f64,
    roll_coupling_kgm: f64,
    yaw_inertia_kgm2: f64,
    roll_inertia_kgm2: f64,
    product_of_inertia_kgm2: f64,
}

impl BodyMass {
    /// Solves M·x = `right` by its structure: v̇_x and v̇_y are eliminated
    /// through the first two rows, which leaves a 2×2 system in (ṙ, ṗ)
    /// whose matrix, a Schur complement of M, is positive definite too, so
    /// no pivoting is needed. About 30 operations, against some 200 for
    /// Gaussian elimination with partial pivoting, which this replaced.
    fn solve(&self, right: [f64; 4]) -> [f64; 4] {
        let (m, a, c, ixz) =
            (self.mass_kg, self.yaw_coupling_kgm, self.roll_coupling_kgm, self.product_of_inertia_kgm2);
        let [r0, r1, r2, r3] = right;
        let yaw = self.yaw_inertia_kgm2 - a * a / m;
        let roll = self.roll_inertia_kgm2 - c * c / m;
        let (yaw_right, roll_right) = (r2 - a * r0 / m, r3 + c * r1 / m);
        let determinant = yaw * roll - ixz * ixz;
        let yaw_acceleration = (yaw_right * roll + ixz * roll_right) / determinant;
        let roll_acceleration = (yaw * roll_right + ixz * yaw_right) / determinant;
        [(r0 - a * yaw_acceleration) / m, (r1 + c * roll_acceleration) / m, yaw_acceleration, roll_acceleration]
    }

    /// M·x, for the tests.
    #[cfg(test)]
    fn times(&self, x: [f64; 4]) -> [f64; 4] {
        let (m, a, c, ixz) =
            (self.mass_kg, self.yaw_coupling_kgm, self.roll_coupling_kgm, self.product_of_inertia_kgm2);
        [
            m * x[0] + a * x[2],
            m * x[1] - c * x[3],
            a * x[0] + self.yaw_inertia_kgm2 * x[2] - ixz * x[3],
            -c * x[1] - ixz * x[2] + self.roll_inertia_kgm2 * x[3],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::build;

    /// Regression: in a spin the wheel's contact speed passed through zero
    /// with the driven wheel spinning at 20 m/s, and the low-speed damping
    /// gave 1 MN of longitudinal force on a 2.2 kN load.
    #[test]
    fn no_tire_force_exceeds_friction_when_a_spinning_wheel_slides_sideways() {
        let spec = crate::config::vehicle::VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let plant = VehiclePlant::new(build::chassis(&spec), build::tire(&spec).expect("tire"), VehicleModel::Ers);
        let mut state = plant.initial_state(0.0);
        state[S::SPEED_Y] = 20.0;
        for wheel in 0..2 {
            state[S::WHEEL_SPEED + wheel] = 50.0;
        }
        let mut rates = [0.0; STATE_DIMENSION];
        let evaluation = plant.evaluate(&state, &mut rates);
        for wheel in 0..4 {
            let load = evaluation.load_n[wheel];
            let peak = plant.tire.longitudinal_shape(load).peak;
            let force = evaluation.longitudinal_force_n[wheel];
            assert!(force.abs() <= peak * (1.0 + 1e-9), "wheel {wheel}: {force} N on {load} N (peak {peak} N)");
        }
        assert!(evaluation.longitudinal_force_n[0] > 1000.0, "the spinning wheel still pushes");
    }

    /// The integrator's right-hand side keeps none of the evaluation, and
    /// its rates are `evaluate`'s to the bit: straight, and steering with
    /// roll, slip angles and a held wheel, on both models.
    #[test]
    fn the_right_hand_side_s_rates_are_the_evaluation_s() {
        let spec = crate::config::vehicle::VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        for model in [VehicleModel::Ers, VehicleModel::Longitudinal] {
            let mut plant = VehiclePlant::new(build::chassis(&spec), build::tire(&spec).expect("tire"), model);
            let mut straight = plant.initial_state(15.0);
            straight[S::SLIP_RATIO] = 0.01;
            straight[S::SLIP_RATIO + 1] = 0.01;
            let mut turning = straight;
            turning[S::SPEED_Y] = 0.4;
            turning[S::YAW_RATE] = 0.2;
            turning[S::ROLL] = 0.03;
            turning[S::ROLL_RATE] = -0.1;
            turning[S::HEADING] = 0.5;
            turning[S::SLIP_RATIO..S::SLIP_RATIO + 4].copy_from_slice(&[0.03, -0.01, 0.002, 0.0]);
            turning[S::SLIP_ANGLE_STATE..S::SLIP_ANGLE_STATE + 4].copy_from_slice(&[0.02, 0.025, -0.01, 0.0]);
            turning[S::BRAKE_MODE + 3] = 1.0;
            for (steer, state) in [(0.0, &straight), (0.05, &turning)] {
                plant.command.steer_angle_rad = steer;
                plant.command.drive_torque_nm = [300.0, 300.0, 0.0, 0.0];
                plant.command.brake_torque_nm = [0.0, 0.0, 50.0, 80.0];
                let (mut evaluated, mut derived) = ([0.0; STATE_DIMENSION], [1.0; STATE_DIMENSION]);
                let evaluation = plant.evaluate(state, &mut evaluated);
                plant.derivatives(0.0, state, &mut derived);
                assert!(evaluation.longitudinal_force_n.iter().any(|force| force.abs() > 100.0), "{model:?}");
                for (index, (ours, theirs)) in evaluated.iter().zip(&derived).enumerate() {
                    assert_eq!(ours.to_bits(), theirs.to_bits(), "{model:?} steer {steer}: rate {index}");
                }
            }
        }
    }

    /// The right wheel of an axle takes the left's corner only when its
    /// inputs are the same to the bit: each wheel's force is the tire's own
    /// at its inputs, whether the two are alike (straight ahead) or differ
    /// in the last bit of the slip.
    #[test]
    fn each_wheel_s_force_is_the_tire_s_at_its_own_inputs() {
        let spec = crate::config::vehicle::VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let plant = VehiclePlant::new(build::chassis(&spec), build::tire(&spec).expect("tire"), VehicleModel::Ers);
        let mut state = plant.initial_state(12.0);
        for wheel in 0..4 {
            state[S::SLIP_RATIO + wheel] = 0.02;
        }
        let mut rates = [0.0; STATE_DIMENSION];
        let alike = plant.evaluate(&state, &mut rates);
        assert_eq!(alike.longitudinal_force_n[0], alike.longitudinal_force_n[1]);
        state[S::SLIP_RATIO + 1] = 0.02_f64.next_up();
        state[S::SLIP_RATIO + 3] = -0.02;
        let differ = plant.evaluate(&state, &mut rates);
        assert_ne!(differ.longitudinal_force_n[0], differ.longitudinal_force_n[1]);
        for evaluation in [alike, differ] {
            for wheel in 0..4 {
                let slip = if evaluation == alike { 0.02 } else { [0.02, 0.02_f64.next_up(), 0.02, -0.02][wheel] };
                let own = plant.tire.forces(evaluation.load_n[wheel], slip, 0.0).longitudinal_n;
                // The low-speed damping adds nothing on a wheel turning with its slip.
                assert_eq!(evaluation.longitudinal_force_n[wheel].to_bits(), own.to_bits(), "wheel {wheel}");
            }
        }
    }

    /// A moving car, its wheels slipping a little, the rear left held by
    /// its brake, with a small steer.
    fn slipping_plant_and_state() -> (VehiclePlant, [f64; STATE_DIMENSION]) {
        let spec = crate::config::vehicle::VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let mut plant = VehiclePlant::new(build::chassis(&spec), build::tire(&spec).expect("tire"), VehicleModel::Ers);
        plant.command.steer_angle_rad = 0.01;
        let mut state = plant.initial_state(15.0);
        for (wheel, slip) in [0.03, 0.02, 0.0, -0.01].into_iter().enumerate() {
            state[S::SLIP_RATIO + wheel] = slip;
            state[S::WHEEL_SPEED + wheel] *= 1.0 + slip;
        }
        state[S::SLIP_ANGLE_STATE] = 0.004;
        state[S::WHEEL_SPEED + 2] = 0.0;
        state[S::BRAKE_MODE + 2] = 0.0;
        (plant, state)
    }

    proptest::proptest! {
        /// Rates carried over a tick and updated for new drive, brake and
        /// driveline inertia are a fresh evaluation's, to rounding.
        #[test]
        fn rederived_rates_are_a_fresh_evaluation_s(
            drive in proptest::array::uniform4(-3000.0..3000.0_f64),
            brake in proptest::array::uniform4(0.0..3000.0_f64),
            inertia in proptest::array::uniform4(0.0..5.0_f64),
        ) {
            let (mut plant, state) = slipping_plant_and_state();
            plant.command.drive_torque_nm = [400.0, 400.0, 0.0, 0.0];
            plant.command.brake_torque_nm = [0.0, 0.0, 900.0, 0.0];
            plant.command.driveline_inertia_kgm2 = [0.8, 0.8, 0.0, 0.0];
            let before = plant.inputs();
            let mut carried = [0.0; STATE_DIMENSION];
            plant.derivatives(0.0, &state, &mut carried);
            plant.command.drive_torque_nm = drive;
            plant.command.brake_torque_nm = brake;
            plant.command.driveline_inertia_kgm2 = inertia;
            plant.rederive(0.0, &state, &mut carried, &before);
            let mut fresh = [0.0; STATE_DIMENSION];
            plant.derivatives(0.0, &state, &mut fresh);
            for (index, (got, want)) in carried.iter().zip(&fresh).enumerate() {
                proptest::prop_assert!((got - want).abs() <= 1e-9 * (1.0 + want.abs()), "rate {index}: {got} vs {want}");
            }
        }
    }

    /// A new steer or grade moves the tires: the rates are then evaluated
    /// afresh, bit for bit.
    #[test]
    fn a_new_steer_or_grade_rederives_afresh() {
        let (mut plant, state) = slipping_plant_and_state();
        for change in [
            |plant: &mut VehiclePlant| plant.command.steer_angle_rad = 0.02,
            |plant: &mut VehiclePlant| plant.set_grade_fraction(0.03),
        ] {
            let before = plant.inputs();
            let mut carried = [0.0; STATE_DIMENSION];
            plant.derivatives(0.0, &state, &mut carried);
            change(&mut plant);
            plant.rederive(0.0, &state, &mut carried, &before);
            let mut fresh = [0.0; STATE_DIMENSION];
            plant.derivatives(0.0, &state, &mut fresh);
            assert_eq!(carried.map(f64::to_bits), fresh.map(f64::to_bits));
        }
    }

    /// Regression: the transfer was m·h·a_x/L, blind to drag and grade.
    #[test]
    fn load_transfer_follows_the_tire_forces_with_drag_and_grade() {
        let spec = crate::config::vehicle::VehicleSpec::builtin("pacifica-stock").expect("built-in").expect("valid");
        let mut plant = VehiclePlant::new(build::chassis(&spec), build::tire(&spec).expect("tire"), VehicleModel::Ers);
        let c = plant.chassis.clone();
        let (mass, height, wheelbase) = (c.mass_kg, c.cg_height_m, c.wheelbase_m());
        let static_rear = mass * GRAVITY_MPS2 * c.cg_to_front_axle_m / wheelbase;
        let rear = |loads: [f64; 4]| loads[2] + loads[3];
        // At rest on a 6 % grade: m·g·sin θ·h/L more on the rear (295 N).
        plant.set_grade_fraction(0.06);
        let angle = 0.06_f64.atan();
        let loads = plant.loads(&plant.initial_state(0.0));
        let expected = mass * GRAVITY_MPS2 * angle.sin() * height / wheelbase;
        assert!((expected - 295.0).abs() < 2.0, "{expected}");
        approx::assert_relative_eq!(loads.iter().sum::<f64>(), mass * GRAVITY_MPS2 * angle.cos(), max_relative = 1e-12);
        approx::assert_relative_eq!(rear(loads) - static_rear * angle.cos(), expected, max_relative = 1e-9);
        // At a steady 100 mph on the level: the drag's h/L.
        plant.set_grade_fraction(0.0);
        let speed = 44.704;
        let loads = plant.loads(&plant.initial_state(speed));
        let drag = 0.5 * c.air_density_kgpm3 * c.drag_area_m2 * speed * speed;
        approx::assert_relative_eq!(rear(loads) - static_rear, drag * height / wheelbase, max_relative = 1e-9);
    }

    proptest::proptest! {
        /// The structured solve inverts the mass matrix over the range of
        /// cars and roll angles (|φ| up to 0.3 rad): M·x gives back the
        /// right-hand side.
        #[test]
        fn the_body_mass_solve_inverts_the_mass_matrix(
            mass_kg in 500.0..5000.0_f64,
            sprung_share in 0.7..0.95_f64,
            roll_arm_m in 0.2..0.8_f64,
            roll_rad in -0.3..0.3_f64,
            yaw_radius_m in 1.0..1.6_f64,
            roll_radius_m in 0.4..0.7_f64,
            product_share in -0.1..0.1_f64,
            right in proptest::array::uniform4(-1.0e5..1.0e5_f64),
        ) {
            let coupling = mass_kg * sprung_share * roll_arm_m;
            let roll_inertia = mass_kg * sprung_share * roll_radius_m * roll_radius_m + coupling * roll_arm_m;
            let yaw_inertia = mass_kg * yaw_radius_m * yaw_radius_m;
            let mass = BodyMass {
                mass_kg,
                yaw_coupling_kgm: coupling * roll_rad,
                roll_coupling_kgm: coupling,
                yaw_inertia_kgm2: yaw_inertia,
                roll_inertia_kgm2: roll_inertia,
                product_of_inertia_kgm2: product_share * (yaw_inertia * roll_inertia).sqrt(),
            };
            let back = mass.times(mass.solve(right));
            let scale = right.iter().fold(1.0_f64, |most, value| most.max(value.abs()));
            for (got, want) in back.iter().zip(&right) {
                proptest::prop_assert!((got - want).abs() <= 1e-9 * scale, "{back:?} against {right:?}");
            }
        }
    }
}
