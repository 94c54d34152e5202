//! Segment densities: the three sets of Yeadon (1990-ii), by segment group.

/// A set of segment densities.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DensitySet {
    /// Dempster (1955), the yeadon package's default.
    #[default]
    Dempster,
    /// Chandler et al. (1975).
    Chandler,
    /// Clauser et al. (1969).
    Clauser,
}

/// The body regions a density applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// Neck and head (solids s5-s7).
    HeadNeck,
    /// Shoulders (s4).
    Shoulders,
    /// Thorax (s2, s3).
    Thorax,
    /// Abdomen and pelvis (s0, s1).
    AbdomenPelvis,
    /// Upper arm (a0, a1 and b0, b1).
    UpperArm,
    /// Forearm (a2, a3).
    Forearm,
    /// Hand (a4-a6).
    Hand,
    /// Thigh (j0-j2).
    Thigh,
    /// Lower leg (j3, j4).
    LowerLeg,
    /// Foot (j5-j8).
    Foot,
}

impl DensitySet {
    /// The density of `group` \[kg/m^3\] (Yeadon 1990-ii, in kg/L times 1000).
    pub fn density(self, group: Group) -> f64 {
        use Group::*;
        let [head_neck, shoulders, thorax, abdomen, upper_arm, forearm, hand, thigh, lower_leg, foot] =
            match self {
                DensitySet::Dempster => {
                    [1110.0, 1040.0, 920.0, 1010.0, 1070.0, 1130.0, 1160.0, 1050.0, 1090.0, 1100.0]
                }
                DensitySet::Chandler => {
                    [1056.0, 853.0, 853.0, 853.0, 1005.0, 1052.0, 1080.0, 1020.0, 1078.0, 1091.0]
                }
                DensitySet::Clauser => {
                    [1070.0, 1019.0, 1019.0, 1019.0, 1056.0, 1089.0, 1109.0, 1044.0, 1085.0, 1084.0]
                }
            };
        match group {
            HeadNeck => head_neck,
            Shoulders => shoulders,
            Thorax => thorax,
            AbdomenPelvis => abdomen,
            UpperArm => upper_arm,
            Forearm => forearm,
            Hand => hand,
            Thigh => thigh,
            LowerLeg => lower_leg,
            Foot => foot,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn densities_of_each_set() {
        assert_eq!(DensitySet::default().density(Group::Thorax), 920.0);
        assert_eq!(DensitySet::Chandler.density(Group::Foot), 1091.0);
        assert_eq!(DensitySet::Clauser.density(Group::HeadNeck), 1070.0);
    }
}
