//! Closed sets of names: an enumeration whose variants each have one spelling, written once in
//! [`closed_names!`], which gives the list, the name, the parse, `Display`, `FromStr` and the
//! serde form (the name as a JSON string) from it.
use std::fmt;

/// A name that is not one of its set's: says which set and lists its names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// What was being named (`fidelity.stepper`, `the view`).
    pub what: &'static str,
    pub got: String,
    pub names: &'static [&'static str],
}

impl UnknownName {
    /// What is wrong, without the set's name: "must be one of a, b; got "x"".
    fn message(&self) -> String {
        format!("must be one of {}; got {:?}", self.names.join(", "), self.got)
    }
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.what, self.message())
    }
}

impl std::error::Error for UnknownName {}

impl From<UnknownName> for crate::Error {
    fn from(e: UnknownName) -> crate::Error {
        crate::Error::invalid(e.what, e.message())
    }
}

#[doc(hidden)]
pub use serde as __serde;

/// An enumeration of unit variants, each with its one spelling:
///
/// ```text
/// stokesbed::closed_names! {
///     /// How a bed starts.
///     pub enum Start("bed") {
///         /// At random.
///         Random = "random",
///         Packed = "packed",
///     }
/// }
/// ```
///
/// It derives `Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash` (attributes before
/// `enum` are kept, `#[derive(Default)]` with a `#[default]` variant among them) and gives `ALL`
/// (declaration order), `NAMES`, `name`, `parse` (an [`UnknownName`] naming the set by the string
/// in parentheses), `Display`, `FromStr` and serde as the name (an unknown one is serde's
/// "unknown variant" error, listing the names). tests/core/names.rs checks each of these.
#[macro_export]
macro_rules! closed_names {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident ($what:literal) {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: [$name; [$($text),+].len()] = [$($name::$variant),+];
            /// Every variant's name, in the same order.
            pub const NAMES: [&'static str; [$($text),+].len()] = [$($text),+];

            /// The one spelling (JSON, URLs, ids, the command line).
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }

            /// The variant spelled `name`; the error lists the names.
            pub fn parse(name: &str) -> ::core::result::Result<$name, $crate::names::UnknownName> {
                Self::ALL.into_iter().find(|x| x.name() == name).ok_or_else(|| $crate::names::UnknownName {
                    what: $what,
                    got: name.to_string(),
                    names: &Self::NAMES,
                })
            }
        }

        impl ::core::fmt::Display for $name {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::core::str::FromStr for $name {
            type Err = $crate::names::UnknownName;
            fn from_str(s: &str) -> ::core::result::Result<$name, $crate::names::UnknownName> {
                $name::parse(s)
            }
        }

        impl $crate::names::__serde::Serialize for $name {
            fn serialize<S: $crate::names::__serde::Serializer>(&self, s: S) -> ::core::result::Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> $crate::names::__serde::Deserialize<'de> for $name {
            fn deserialize<D: $crate::names::__serde::Deserializer<'de>>(d: D) -> ::core::result::Result<$name, D::Error> {
                struct Visitor;
                impl $crate::names::__serde::de::Visitor<'_> for Visitor {
                    type Value = $name;
                    fn expecting(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                        write!(f, "one of {}", $name::NAMES.join(", "))
                    }
                    fn visit_str<E: $crate::names::__serde::de::Error>(self, v: &str) -> ::core::result::Result<$name, E> {
                        $name::parse(v).map_err(|_| E::unknown_variant(v, &$name::NAMES))
                    }
                }
                d.deserialize_str(Visitor)
            }
        }
    };
}
