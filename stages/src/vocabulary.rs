//! How ptolife's named choices are spelled: the [`vocabulary!`] macro defines an enum of choices
//! with one name per choice, the name the pipeline file, the command line and the tables use
//! alike (serde, [`std::str::FromStr`], [`std::fmt::Display`], the JSON schema), and
//! [`UnknownName`], the error of a name that is none of them. The choices themselves are
//! defined beside the computations they select (`dynamics::driveline`, `dynamics::shao2022`,
//! `fatigue::vocabulary`).

/// A name that is none of a vocabulary's.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {kind} `{name}`; expected one of {}", expected.join(", "))]
pub struct UnknownName {
    /// What was named, `residue policy`.
    pub kind: &'static str,
    /// The name given.
    pub name: String,
    /// The names there are.
    pub expected: &'static [&'static str],
}

/// Counts identifiers, for the length of a vocabulary's `ALL`.
#[doc(hidden)]
#[macro_export]
macro_rules! count_names {
    () => { 0usize };
    ($head:ident $($tail:ident)*) => { 1usize + $crate::count_names!($($tail)*) };
}

/// An enum of named choices: `Variant = "name"` for each, and a `kind` that error messages call it
/// by. Generates `ALL` (in declaration order, which is also each variant's index), `NAMES`,
/// `name()`, `Display`, `FromStr` (with [`UnknownName`]), and serde and JSON-schema impls that
/// spell each variant by its name.
#[macro_export]
macro_rules! vocabulary {
    (
        $(#[$meta:meta])*
        pub enum $enum:ident ($kind:literal) {
            $( $(#[$vmeta:meta])* $variant:ident = $name:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(
            Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord,
            serde::Serialize, serde::Deserialize, schemars::JsonSchema,
        )]
        pub enum $enum {
            $( $(#[$vmeta])* #[serde(rename = $name)] $variant ),+
        }

        impl $enum {
            /// Every choice, in declaration order.
            pub const ALL: [$enum; $crate::count_names!($($variant)+)] = [$($enum::$variant),+];

            /// The names of [`Self::ALL`].
            pub const NAMES: [&'static str; $crate::count_names!($($variant)+)] = [$($name),+];

            /// The name in the pipeline file, on the command line and in the tables.
            pub fn name(self) -> &'static str {
                match self {
                    $($enum::$variant => $name),+
                }
            }
        }

        impl std::fmt::Display for $enum {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $enum {
            type Err = $crate::vocabulary::UnknownName;

            fn from_str(name: &str) -> Result<Self, Self::Err> {
                match name {
                    $($name => Ok($enum::$variant),)+
                    _ => Err($crate::vocabulary::UnknownName {
                        kind: $kind,
                        name: name.to_string(),
                        expected: &Self::NAMES,
                    }),
                }
            }
        }
    };
}

#[cfg(test)]
mod tests {
    crate::vocabulary! {
        /// A test vocabulary.
        pub enum Colour ("colour") {
            /// The first.
            Red = "red",
            /// The second.
            DeepBlue = "deep-blue",
        }
    }

    #[test]
    fn every_spelling_is_the_same_name() {
        for c in Colour::ALL {
            assert_eq!(c.to_string(), c.name());
            assert_eq!(c.name().parse::<Colour>(), Ok(c));
            let yaml = serde_json::to_string(&c).unwrap();
            assert_eq!(yaml, format!("\"{}\"", c.name()));
            assert_eq!(serde_json::from_str::<Colour>(&yaml).unwrap(), c);
        }
        assert_eq!(Colour::ALL[1] as usize, 1);
        let e = "green".parse::<Colour>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown colour `green`; expected one of red, deep-blue"
        );
        let e = serde_json::from_str::<Colour>("\"green\"").unwrap_err();
        assert!(
            e.to_string().contains("expected `red` or `deep-blue`"),
            "{e}"
        );
        let schema = serde_json::to_value(schemars::schema_for!(Colour)).unwrap();
        assert!(schema.to_string().contains("deep-blue"), "{schema}");
    }
}
