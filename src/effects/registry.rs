//! The macros that turn the list of registered effects into the scene's
//! `[effects]` table and the set of effects it builds.

/// `registry! { name: Spec, ... }` makes the scene's `[effects]` table
/// (`EffectsSpec`, one optional table per name), its validation and the set
/// of effects it builds (`Registered`, in the order listed).
macro_rules! registry {
    ($($name:ident: $spec:ty),* $(,)?) => {
        /// The effects a scene switches on; an absent table is an effect not simulated.
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct EffectsSpec {
            $(
                /// The effect's table, `[effects.<field name>]`; `None`: not simulated.
                pub $name: Option<$spec>,
            )*
        }

        /// Every effect a scene can switch on, each present or not.
        pub type Registered = nest_type!($(Option<<$spec as EffectSpec>::Effect>),*);

        impl EffectsSpec {
            /// The first rule a table breaks, as (`effects.<name>.<key>`, reason).
            pub fn validate(&self, context: &Context) -> Result<(), (String, String)> {
                $(if let Some(spec) = &self.$name {
                    spec.validate(context).map_err(|(key, reason)| {
                        (format!("effects.{}.{key}", stringify!($name)).trim_end_matches('.').to_string(), reason)
                    })?;
                })*
                Ok(())
            }

            /// Reads the files the switched-on effects' tables name.
            pub fn load_files(&mut self, folder: &std::path::Path) -> Result<(), FileError> {
                $(if let Some(spec) = &mut self.$name {
                    spec.load_files(folder)?;
                })*
                Ok(())
            }

            /// Whether a switched-on effect advances material `material`'s reaction.
            pub fn advances(&self, material: usize, context: &Context) -> bool {
                false $(|| self.$name.as_ref().is_some_and(|spec| spec.advances(material, context)))*
            }

            /// The switched-on effects, built from their validated tables.
            pub fn build(&self, context: &Context) -> Registered {
                nest_value!($(self.$name.as_ref().map(|spec| spec.build(context))),*)
            }
        }
    };
}

macro_rules! nest_type {
    () => { () };
    ($first:ty $(, $rest:ty)*) => { ($first, nest_type!($($rest),*)) };
}

macro_rules! nest_value {
    () => { () };
    ($first:expr $(, $rest:expr)*) => { ($first, nest_value!($($rest),*)) };
}
