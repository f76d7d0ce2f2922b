//! The fatigue chain's named choices: which gear of the pair ([`GearRole`]), which failure it is
//! rated for ([`FailureMode`]), how cycles are found and closed ([`RainflowMethod`],
//! [`ResiduePolicy`]) and how stresses below the knee count ([`MinerRule`]).

crate::vocabulary! {
    /// Which gear of a mesh.
    pub enum GearRole ("gear role") {
        /// The driving gear.
        Pinion = "pinion",
        /// The driven gear.
        Wheel = "wheel",
    }
}

crate::vocabulary! {
    /// The failure mode a stress history is rated against.
    pub enum FailureMode ("failure mode") {
        /// Tooth-root bending fatigue (ISO 6336-3).
        Bending = "bending",
        /// Flank pitting (ISO 6336-2).
        Contact = "contact",
    }
}

crate::vocabulary! {
    /// How cycles are closed from the turning points.
    pub enum RainflowMethod ("rainflow method") {
        /// ASTM E1049-85 §5.4.4: three points X, Y; Y closes when |X| ≥ |Y|. A range that holds
        /// the starting point is not counted at once (ASTM counts it as a half cycle) but passed
        /// on to the residue, so that the [`ResiduePolicy`] decides; with [`ResiduePolicy::Half`]
        /// the result is ASTM's.
        ThreePoint = "astm",
        /// Four points A, B, C, D: the inner range B–C closes when it is no larger than either
        /// neighbour. The full cycles are those of the three-point method; the residue is the
        /// same sequence.
        FourPoint = "four-point",
    }
}

crate::vocabulary! {
    /// What is done with the residue, the reversals left unclosed at the end.
    pub enum ResiduePolicy ("residue policy") {
        /// Dropped.
        Discard = "discard",
        /// Each range between successive residue points is a half cycle (ASTM E1049).
        Half = "half",
        /// Each such range is a full cycle (conservative).
        Full = "full",
        /// The residue followed by itself is counted again with the four-point method, and its
        /// full cycles kept (ISO 12110-2: the load history repeats).
        Repeated = "repeated",
    }
}

crate::vocabulary! {
    /// How stresses below the knee stress count (Haibach's modifications of Miner's rule).
    pub enum MinerRule ("Miner rule") {
        /// Miner's original rule: no damage below the knee (slope ∞, an endurance limit).
        Original = "original",
        /// Elementary Miner: the slope k continues below the knee.
        Elementary = "elementary",
        /// Haibach: slope 2k − 1 below the knee.
        Haibach = "haibach",
    }
}

impl MinerRule {
    /// The slope below the knee of a curve whose last segment has slope `knee_slope` k: ∞, k or
    /// 2k − 1.
    pub fn slope_below_knee(self, knee_slope: f64) -> f64 {
        match self {
            MinerRule::Original => f64::INFINITY,
            MinerRule::Elementary => knee_slope,
            MinerRule::Haibach => 2.0 * knee_slope - 1.0,
        }
    }
}
