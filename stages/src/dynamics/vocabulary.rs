//! The dynamics' named choices that the rest of ptolife shares: the gear position a drive mode
//! runs in ([`GearPosition`]).

crate::vocabulary! {
    /// The gear position of the PTO gearbox: which driven gear the sliding sleeve (gear 5)
    /// engages.
    pub enum GearPosition ("gear position") {
        /// Gear 5 engages gear 3: power through the 18/66 pair 1–3 (ratio 3.667).
        Pto540 = "pto540",
        /// Gear 5 engages gear 4: power through the 22/41 pair 2–4 (ratio 1.864).
        Pto1000 = "pto1000",
    }
}

impl GearPosition {
    /// The nominal PTO speed the position is named after \[r/min\].
    pub fn nominal_pto_speed_rpm(self) -> u32 {
        match self {
            GearPosition::Pto540 => 540,
            GearPosition::Pto1000 => 1000,
        }
    }
}
