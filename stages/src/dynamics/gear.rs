//! Involute spur gear geometry and the contact path of a gear pair: the radii, tooth thickness and
//! line-of-action positions that mesh stiffness, friction direction and tooth stress all build on.

use std::f64::consts::PI;

/// Involute function `inv(α) = tan α − α`.
pub fn involute(angle_rad: f64) -> f64 {
    angle_rad.tan() - angle_rad
}

/// An external involute spur gear cut by a standard basic rack without profile shift
/// (ISO 53 profile A: addendum 1.0·m, dedendum 1.25·m).
#[derive(Debug, Clone, PartialEq)]
pub struct GearGeometry {
    /// Number of teeth z.
    pub teeth: u32,
    /// Normal module m \[m\] (the paper's Table 2 gives 6 mm for gears 2 and 4).
    pub module_m: f64,
    /// Face width b \[m\].
    pub face_width_m: f64,
    /// Pressure angle α0 of the basic rack \[rad\] (20° in Table 2).
    pub pressure_angle_rad: f64,
    /// Radius of the bore on the shaft \[m\]; the inner radius of the gear body for the
    /// fillet-foundation compliance and for the mass and inertia.
    pub bore_radius_m: f64,
    /// Addendum coefficient h*a of the basic rack (1.0).
    pub addendum_coefficient: f64,
    /// Dedendum coefficient h*f of the basic rack (1.25).
    pub dedendum_coefficient: f64,
    /// Root fillet radius coefficient ρ*fP of the basic rack (0.38, ISO 53 profile A), which
    /// shapes the root fillet the ISO 6336-3 root stress is evaluated in.
    pub root_fillet_coefficient: f64,
    /// The flanks' profile modification (none by default): material taken off the involute
    /// towards the tip and the root, which the loaded contact sees as a gap.
    pub profile: ProfileModification,
    /// The flanks' lead modification (none by default): material taken off towards the ends of
    /// the face, which the loaded contact sees as a gap across the face.
    pub lead: LeadModification,
}

/// The lead modification of one gear's flanks, symmetric about the middle of its face.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LeadModification {
    /// Lead crowning C_β: taken off at both ends of the face, growing with the square of the
    /// distance from its middle \[m\].
    pub crowning_m: f64,
    /// End relief C_I: taken off at both ends, growing linearly from nothing over
    /// `end_relief_width_m` \[m\].
    pub end_relief_m: f64,
    /// How far the end relief reaches in from each end of the face \[m\].
    pub end_relief_width_m: f64,
}

crate::vocabulary! {
    /// How a relief grows from its start to its end.
    pub enum ReliefShape ("relief shape") {
        /// In proportion to the roll length from its start.
        Linear = "linear",
        /// With the square of the roll length from its start.
        Parabolic = "parabolic",
    }
}

/// A relief of one end of the flank: `amount_m` taken off where the flank ends (the tip, or the
/// root form circle), growing from nothing at `start_radius_m` as `shape` says over the roll
/// length ξ = √(r² − rb²) between.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relief {
    /// C_a or C_f, the relief at the flank's end \[m\].
    pub amount_m: f64,
    /// Where it starts, the radius of the start diameter d_Ca or d_Cf \[m\].
    pub start_radius_m: f64,
    /// Linear or parabolic.
    pub shape: ReliefShape,
}

/// The profile modification of one gear's flanks: tip relief and root relief, each optional.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProfileModification {
    /// Relief towards the tip, from its start diameter out to the tip.
    pub tip: Option<Relief>,
    /// Relief towards the root, from its start diameter in to the root form circle.
    pub root: Option<Relief>,
}

impl GearGeometry {
    /// A standard gear (addendum 1.0·m, dedendum 1.25·m).
    pub fn standard(
        teeth: u32,
        module_m: f64,
        face_width_m: f64,
        pressure_angle_rad: f64,
        bore_radius_m: f64,
    ) -> Self {
        Self {
            teeth,
            module_m,
            face_width_m,
            pressure_angle_rad,
            bore_radius_m,
            addendum_coefficient: 1.0,
            dedendum_coefficient: 1.25,
            root_fillet_coefficient: 0.38,
            profile: ProfileModification::default(),
            lead: LeadModification::default(),
        }
    }

    /// The material the lead modification takes off at `y_m` from the middle of the face,
    /// along the flank's normal \[m\].
    pub fn lead_relief_m(&self, y_m: f64) -> f64 {
        let half = 0.5 * self.face_width_m;
        let lead = &self.lead;
        let crowning = lead.crowning_m * (y_m / half).powi(2);
        let into_end = y_m.abs() - (half - lead.end_relief_width_m);
        let end = if lead.end_relief_width_m > 0.0 && into_end > 0.0 {
            lead.end_relief_m * into_end / lead.end_relief_width_m
        } else {
            0.0
        };
        crowning + end
    }

    /// Roll length ξ = √(r² − rb²) of radius `radius_m` on the involute, 0 below the base
    /// circle \[m\].
    pub fn roll_length_m(&self, radius_m: f64) -> f64 {
        let rb = self.base_radius_m();
        (radius_m * radius_m - rb * rb).max(0.0).sqrt()
    }

    /// The material the profile modification takes off the involute at radius `radius_m`,
    /// along the flank's normal \[m\]: what a contact there stands off the unmodified mate by.
    pub fn relief_m(&self, radius_m: f64) -> f64 {
        let roll = self.roll_length_m(radius_m);
        let grown = |relief: &Relief, from: f64, to: f64| {
            let u = ((roll - from) / (to - from)).clamp(0.0, 1.0);
            relief.amount_m
                * match relief.shape {
                    ReliefShape::Linear => u,
                    ReliefShape::Parabolic => u * u,
                }
        };
        let tip = self.profile.tip.as_ref().map_or(0.0, |r| {
            grown(
                r,
                self.roll_length_m(r.start_radius_m),
                self.roll_length_m(self.tip_radius_m()),
            )
        });
        let root = self.profile.root.as_ref().map_or(0.0, |r| {
            grown(
                r,
                self.roll_length_m(r.start_radius_m),
                self.roll_length_m(self.form_radius_m()),
            )
        });
        tip + root
    }

    /// Pitch radius r = m·z/2 \[m\].
    pub fn pitch_radius_m(&self) -> f64 {
        self.module_m * f64::from(self.teeth) / 2.0
    }

    /// Base radius rb = r·cos α0 \[m\].
    pub fn base_radius_m(&self) -> f64 {
        self.pitch_radius_m() * self.pressure_angle_rad.cos()
    }

    /// Tip radius ra = r + h*a·m \[m\].
    pub fn tip_radius_m(&self) -> f64 {
        self.pitch_radius_m() + self.addendum_coefficient * self.module_m
    }

    /// Root radius rf = r − h*f·m \[m\].
    pub fn root_radius_m(&self) -> f64 {
        self.pitch_radius_m() - self.dedendum_coefficient * self.module_m
    }

    /// Base pitch pb = π·m·cos α0 \[m\].
    pub fn base_pitch_m(&self) -> f64 {
        PI * self.module_m * self.pressure_angle_rad.cos()
    }

    /// Half the angle the tooth subtends at the centre on the base circle,
    /// ψb = π/(2z) + inv α0 \[rad\].
    pub fn base_half_tooth_angle_rad(&self) -> f64 {
        PI / (2.0 * f64::from(self.teeth)) + involute(self.pressure_angle_rad)
    }

    /// Half the angle the tooth subtends at the centre at radius `radius_m` on the involute,
    /// ψ(R) = ψb − inv(arccos(rb/R)) \[rad\]. Below the base circle the involute does not exist
    /// and ψb is returned.
    pub fn half_tooth_angle_rad(&self, radius_m: f64) -> f64 {
        let rb = self.base_radius_m();
        if radius_m <= rb {
            return self.base_half_tooth_angle_rad();
        }
        self.base_half_tooth_angle_rad() - involute((rb / radius_m).acos())
    }

    /// Radius of the root form circle, where the involute flank generated by the basic rack ends
    /// and the fillet begins \[m\]: the rack's straight flank reaches h_FfP = hfP − ρfP·(1 − sin α0)
    /// below the reference line, so r_Ff = √(rb² + (r·sin α0 − h_FfP/sin α0)²); the base radius
    /// where the rack would undercut.
    pub fn form_radius_m(&self) -> f64 {
        let alpha = self.pressure_angle_rad;
        let straight_flank_depth_m = self.module_m
            * (self.dedendum_coefficient - self.root_fillet_coefficient * (1.0 - alpha.sin()));
        let roll = self.pitch_radius_m() * alpha.sin() - straight_flank_depth_m / alpha.sin();
        if roll <= 0.0 {
            self.base_radius_m()
        } else {
            self.base_radius_m().hypot(roll)
        }
    }

    /// Whether the root circle lies inside the base circle, so that a non-involute root segment
    /// joins the involute to the root.
    pub fn has_root_segment(&self) -> bool {
        self.root_radius_m() < self.base_radius_m()
    }

    /// Volume of the gear body as a ring between the bore and the pitch circle \[m³\]: the teeth
    /// above the pitch circle and the tooth spaces below it roughly cancel.
    pub fn body_volume_m3(&self) -> f64 {
        let r = self.pitch_radius_m();
        PI * (r * r - self.bore_radius_m * self.bore_radius_m) * self.face_width_m
    }

    /// Polar moment of inertia per unit mass of that ring, (r² + r_bore²)/2 \[m²\].
    pub fn radius_of_gyration_squared_m2(&self) -> f64 {
        let r = self.pitch_radius_m();
        (r * r + self.bore_radius_m * self.bore_radius_m) / 2.0
    }
}

/// The elastic constants and density of the gear material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearMaterial {
    /// Young's modulus E \[Pa\] (206.8 GPa in Table 2).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν (0.3 in Table 2).
    pub poisson_ratio: f64,
    /// Density \[kg/m³\] (7850 for steel).
    pub density_kg_per_m3: f64,
}

impl Default for GearMaterial {
    fn default() -> Self {
        Self {
            youngs_modulus_pa: 206.8e9,
            poisson_ratio: 0.3,
            density_kg_per_m3: 7850.0,
        }
    }
}

impl GearMaterial {
    /// Shear modulus G = E / (2(1 + ν)) \[Pa\].
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))
    }
}

/// Two external gears in mesh at the standard centre distance. Positions along the line of action
/// are measured from the point where it touches the pinion's base circle.
#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    /// The driving gear (gear 2 or gear 1 in the paper).
    pub pinion: GearGeometry,
    /// The driven gear (gear 4 or gear 3).
    pub wheel: GearGeometry,
}

impl GearPair {
    /// Standard centre distance a = r1 + r2 \[m\].
    pub fn centre_distance_m(&self) -> f64 {
        self.pinion.pitch_radius_m() + self.wheel.pitch_radius_m()
    }

    /// The minimum normal backlash ISO/TR 10064-2 recommends for industrial drives,
    /// j_bn,min = ⅔·(0.06 + 0.0005·a + 0.03·mn) mm with a and mn in mm \[m\]: what the tooth
    /// thickness allowances of a pair must leave at least, and the default of a mesh's
    /// backlash (0.223 mm for the 22/41 pair at 189 mm).
    pub fn minimum_backlash_m(&self) -> f64 {
        let (a_mm, m_mm) = (1e3 * self.centre_distance_m(), 1e3 * self.pinion.module_m);
        2.0 / 3.0 * (0.06 + 0.0005 * a_mm + 0.03 * m_mm) * 1e-3
    }

    /// Speed ratio n_pinion / n_wheel = z_wheel / z_pinion.
    pub fn ratio(&self) -> f64 {
        f64::from(self.wheel.teeth) / f64::from(self.pinion.teeth)
    }

    /// Length of the line of action between the two base-circle tangency points,
    /// a·sin α0 \[m\].
    pub fn line_of_action_length_m(&self) -> f64 {
        self.centre_distance_m() * self.pinion.pressure_angle_rad.sin()
    }

    /// Line-of-action position of the pinion's outer point of single pair contact, one base pitch
    /// after the start of contact \[m\]: ISO 6336-3 method B loads the pinion tooth there.
    pub fn pinion_outer_single_contact_m(&self) -> f64 {
        self.contact_start_m() + self.pinion.base_pitch_m()
    }

    /// Line-of-action position of the wheel's outer point of single pair contact, one base pitch
    /// before the end of contact \[m\].
    pub fn wheel_outer_single_contact_m(&self) -> f64 {
        self.contact_end_m() - self.pinion.base_pitch_m()
    }

    /// Start of contact, where the wheel's tip circle cuts the line of action \[m\].
    pub fn contact_start_m(&self) -> f64 {
        let (ra, rb) = (self.wheel.tip_radius_m(), self.wheel.base_radius_m());
        self.line_of_action_length_m() - (ra * ra - rb * rb).sqrt()
    }

    /// End of contact, where the pinion's tip circle cuts the line of action \[m\].
    pub fn contact_end_m(&self) -> f64 {
        let (ra, rb) = (self.pinion.tip_radius_m(), self.pinion.base_radius_m());
        (ra * ra - rb * rb).sqrt()
    }

    /// The pitch point rb1·tan α0 \[m\], where sliding changes direction.
    pub fn pitch_point_m(&self) -> f64 {
        self.pinion.base_radius_m() * self.pinion.pressure_angle_rad.tan()
    }

    /// Transverse contact ratio εα = (length of contact) / pb.
    pub fn contact_ratio(&self) -> f64 {
        (self.contact_end_m() - self.contact_start_m()) / self.pinion.base_pitch_m()
    }

    /// Radius on the pinion of the contact point at line-of-action position `s_m` \[m\].
    pub fn pinion_contact_radius_m(&self, s_m: f64) -> f64 {
        self.pinion.base_radius_m().hypot(s_m)
    }

    /// Radius on the wheel of the contact point at line-of-action position `s_m` \[m\].
    pub fn wheel_contact_radius_m(&self, s_m: f64) -> f64 {
        self.wheel
            .base_radius_m()
            .hypot(self.line_of_action_length_m() - s_m)
    }

    /// A tooth pair outside the path of contact, at the rigid-body position where its involutes
    /// would meet at line-of-action position `s_m`: before the start of contact the wheel's tip
    /// corner stands off the pinion's flank, after its end the pinion's tip corner stands off the
    /// wheel's. `None` inside the path, or where the corner would meet the other flank below its
    /// form circle (there is no involute to meet).
    ///
    /// The gap is measured as the mesh deflection rb1·θ1 − rb2·θ2 that closes it: involutes of one
    /// base circle are parallel curves, a normal distance rb·Δφ apart for start angles Δφ apart
    /// (φ(P) = arg P − inv(arccos(rb/|P|)) about the gear's centre), and turning the gear whose
    /// flank is met by Δθ moves its flank by rb·Δθ along that normal. This is the extended tooth
    /// contact of a loaded pair: the pair touches once the mesh deflects by the gap.
    pub fn corner_contact(&self, s_m: f64) -> Option<CornerContact> {
        let alpha = self.pinion.pressure_angle_rad;
        let (rb1, rb2) = (self.pinion.base_radius_m(), self.wheel.base_radius_m());
        let length = self.line_of_action_length_m();
        // The frame: pinion centre at the origin, wheel centre at (a, 0), the line of action
        // from T1 = rb1·(cos α, sin α) along (sin α, −cos α).
        let wheel_centre = (self.centre_distance_m(), 0.0);
        let involute_angle = |p: (f64, f64), centre: (f64, f64), rb: f64| {
            let (x, y) = (p.0 - centre.0, p.1 - centre.1);
            let r = x.hypot(y);
            y.atan2(x) - involute((rb / r).acos())
        };
        // The point of an involute of start angle φ0 about `centre`, at roll λ (in base radii).
        let involute_point = |centre: (f64, f64), rb: f64, start: f64, roll: f64| {
            let psi = start + roll;
            (
                centre.0 + rb * (psi.cos() + roll * psi.sin()),
                centre.1 + rb * (psi.sin() - roll * psi.cos()),
            )
        };
        let pinion_flank = alpha - s_m / rb1;
        let wheel_flank = alpha + PI - (length - s_m) / rb2;
        if s_m < self.contact_start_m() {
            let (ra2, rb2_sq) = (self.wheel.tip_radius_m(), rb2 * rb2);
            let corner = involute_point(
                wheel_centre,
                rb2,
                wheel_flank,
                (ra2 * ra2 - rb2_sq).sqrt() / rb2,
            );
            let radius = corner.0.hypot(corner.1);
            (radius >= self.pinion.form_radius_m()).then(|| CornerContact {
                gap_m: rb1 * wrapped(pinion_flank - involute_angle(corner, (0.0, 0.0), rb1)),
                pinion_radius_m: radius,
                wheel_radius_m: ra2,
            })
        } else if s_m > self.contact_end_m() {
            let ra1 = self.pinion.tip_radius_m();
            let corner = involute_point(
                (0.0, 0.0),
                rb1,
                pinion_flank,
                (ra1 * ra1 - rb1 * rb1).sqrt() / rb1,
            );
            let radius = (corner.0 - wheel_centre.0).hypot(corner.1 - wheel_centre.1);
            (radius >= self.wheel.form_radius_m()).then(|| CornerContact {
                gap_m: rb2 * wrapped(wheel_flank - involute_angle(corner, wheel_centre, rb2)),
                pinion_radius_m: ra1,
                wheel_radius_m: radius,
            })
        } else {
            None
        }
    }
}

/// An angle difference brought into [−π, π).
fn wrapped(angle_rad: f64) -> f64 {
    (angle_rad + PI).rem_euclid(2.0 * PI) - PI
}

/// A tip corner standing off the other gear's flank (see [`GearPair::corner_contact`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerContact {
    /// The mesh deflection at which the corner touches \[m\].
    pub gap_m: f64,
    /// Radius on the pinion where the two touch \[m\]: its tip after the path, its flank before.
    pub pinion_radius_m: f64,
    /// Radius on the wheel where the two touch \[m\].
    pub wheel_radius_m: f64,
}

/// The paper's 1000 pair (Table 2: 22/41 teeth, module 6, width 28 mm), for the tests of every
/// module that computes something of it.
#[cfg(test)]
pub(crate) fn pair_22_41() -> GearPair {
    let a = 20f64.to_radians();
    GearPair {
        pinion: GearGeometry::standard(22, 6e-3, 28e-3, a, 25e-3),
        wheel: GearGeometry::standard(41, 6e-3, 28e-3, a, 35e-3),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn corner_gaps_vanish_at_the_ends_of_the_path_and_grow_quadratically_beyond() {
        let p = pair_22_41();
        let (start, end) = (p.contact_start_m(), p.contact_end_m());
        for (edge, outward) in [(start, -1.0), (end, 1.0)] {
            let at = |d: f64| p.corner_contact(edge + outward * d).unwrap().gap_m;
            // At the end of the path the corner lies on the other flank: no gap (1e-12 m is
            // rounding of the trigonometry at these radii).
            assert!(at(1e-9).abs() < 1e-12, "{}", at(1e-9));
            let (g1, g2) = (at(0.25e-3), at(0.5e-3));
            assert!(g1 > 0.0 && g2 > g1, "{g1} {g2}");
            // A corner leaves a flank along a parabola: twice the distance, four times the gap
            // (within 2 %: the next term of the expansion).
            assert_relative_eq!(g2 / g1, 4.0, max_relative = 0.02);
        }
        // Inside the path there is no corner contact.
        assert!(p.corner_contact(0.5 * (start + end)).is_none());
    }

    #[test]
    fn corner_gaps_of_equal_gears_mirror_each_other() {
        // Two equal gears: the approach (wheel corner on the pinion flank) and the recess (pinion
        // corner on the wheel flank) are the same geometry mirrored, by two different formulas.
        let a = 20f64.to_radians();
        let g = GearGeometry::standard(30, 5e-3, 20e-3, a, 30e-3);
        let p = GearPair {
            pinion: g.clone(),
            wheel: g,
        };
        for d in [0.1e-3, 0.4e-3, 0.8e-3] {
            let before = p.corner_contact(p.contact_start_m() - d).unwrap();
            let after = p.corner_contact(p.contact_end_m() + d).unwrap();
            assert_relative_eq!(before.gap_m, after.gap_m, max_relative = 1e-9);
            assert_relative_eq!(
                before.pinion_radius_m,
                after.wheel_radius_m,
                max_relative = 1e-12
            );
        }
    }

    #[test]
    fn the_form_circle_lies_between_base_and_the_start_of_contact() {
        // z = 22, m = 6: h_FfP = (1.25 − 0.38·(1 − sin 20°))·6 = 5.99982 mm,
        // roll 66·sin 20° − 5.99982/sin 20° = 5.03103 mm, r_Ff = √(62.0197² + 5.03103²) = 62.2234 mm.
        let p = pair_22_41();
        assert_relative_eq!(p.pinion.form_radius_m(), 62.2234e-3, max_relative = 1e-5);
        assert!(p.pinion.form_radius_m() < p.pinion_contact_radius_m(p.contact_start_m()));
        assert!(p.wheel.form_radius_m() < p.wheel_contact_radius_m(p.contact_end_m()));
    }

    #[test]
    fn table2_base_radii_follow_from_module_and_teeth() {
        // Table 2 rounds rb to 62 and 116 mm; r·cos 20° gives 62.02 and 115.58 mm (0.4 %).
        let p = pair_22_41();
        assert_relative_eq!(p.pinion.base_radius_m(), 62e-3, max_relative = 0.001);
        assert_relative_eq!(p.wheel.base_radius_m(), 116e-3, max_relative = 0.004);
        assert_relative_eq!(p.centre_distance_m(), 0.189, max_relative = 1e-12);
    }

    #[test]
    fn contact_ratio_of_the_22_41_pair_is_about_1_65() {
        // Hand calculation: (36.57 + 57.29 − 64.64) mm / 17.71 mm = 1.650.
        assert_relative_eq!(pair_22_41().contact_ratio(), 1.650, max_relative = 0.002);
    }

    #[test]
    fn tooth_half_angle_shrinks_to_the_tip() {
        let g = pair_22_41().pinion;
        let at_pitch = g.half_tooth_angle_rad(g.pitch_radius_m());
        // At the pitch circle the tooth thickness is half the circular pitch: ψ = π/(2z).
        assert_relative_eq!(at_pitch, PI / 44.0, max_relative = 1e-12);
        assert!(g.half_tooth_angle_rad(g.tip_radius_m()) > 0.0);
        assert!(g.half_tooth_angle_rad(g.tip_radius_m()) < at_pitch);
    }
}
