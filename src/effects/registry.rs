//! The macros that turn a list of effects into one flat set of effects:
//! `effect_set!` makes the set (a struct with one optional field per
//! effect, and the `Effect` that runs each present one in order), and
//! `registry!` the scene's `[effects]` table with the set it builds.

/// `effect_set! { pub struct Set / Sums { name: EffectType, ... } }` makes
/// `Set`, one `Option` field per effect (absent: none of its hooks runs and
/// it allocates nothing), `Sums`, what each sums over a particle's pairs,
/// and the `Effect` of the whole set: every hook of every present effect,
/// in the order listed. The pair loop is compiled for the set, so no hook
/// is a virtual call. Code outside the crate makes its own set the same
/// way, the registered effects among its fields.
#[macro_export]
macro_rules! effect_set {
    (
        $(#[$meta:meta])*
        $vis:vis struct $set:ident / $sums:ident { $($name:ident: $effect:ty),* $(,)? }
    ) => {
        $(#[$meta])*
        #[derive(Default)]
        $vis struct $set {
            $(
                #[doc = concat!("The `", stringify!($name), "` effect, if switched on.")]
                pub $name: Option<$effect>,
            )*
        }

        #[doc = concat!("What each effect of [`", stringify!($set), "`] sums over a particle's pairs.")]
        #[derive(Clone, Copy, Default, bytemuck::Pod, bytemuck::Zeroable)]
        #[repr(C)]
        $vis struct $sums {
            $(
                #[doc = concat!("The `", stringify!($name), "` effect's sum.")]
                pub $name: <$effect as $crate::effects::Effect>::PairSum,
            )*
        }

        impl $crate::effects::Effect for $set {
            type PairSum = $sums;

            fn start<const D: usize>(&mut self, particles: &$crate::particles::Particles<D>) {
                $(if let Some(effect) = &mut self.$name {
                    effect.start(particles);
                })*
            }

            fn before_density<const D: usize>(
                &mut self,
                evaluation: &$crate::effects::Evaluation,
                particles: &$crate::particles::Particles<D>,
            ) {
                $(if let Some(effect) = &mut self.$name {
                    effect.before_density(evaluation, particles);
                })*
            }

            fn shared_fields<'a>(&'a mut self, out: &mut Vec<&'a mut [u8]>) {
                $(if let Some(effect) = &mut self.$name {
                    effect.shared_fields(out);
                })*
            }

            fn before_forces<const D: usize>(
                &mut self,
                evaluation: &$crate::effects::Evaluation,
                particles: &$crate::particles::Particles<D>,
            ) {
                $(if let Some(effect) = &mut self.$name {
                    effect.before_forces(evaluation, particles);
                })*
            }

            fn solve_smoothing<const D: usize>(
                &self,
                mass: f64,
                eta: f64,
                h: f64,
                sums: &mut impl FnMut(f64) -> (f64, f64),
            ) -> $crate::effects::Smoothing {
                $(if let Some(effect) = &self.$name {
                    match effect.solve_smoothing::<D>(mass, eta, h, sums) {
                        $crate::effects::Smoothing::Fixed => {}
                        solved => return solved,
                    }
                })*
                $crate::effects::Smoothing::Fixed
            }

            fn record_smoothing(&mut self, iterations: u64) {
                $(if let Some(effect) = &mut self.$name {
                    effect.record_smoothing(iterations);
                })*
            }

            #[inline]
            fn material_state(
                &self,
                i: usize,
                material: u32,
                state: &mut $crate::materials::MaterialState,
            ) {
                $(if let Some(effect) = &self.$name {
                    effect.material_state(i, material, state);
                })*
            }

            #[inline]
            fn pair<const D: usize>(
                &self,
                pair: &$crate::effects::Pair<D>,
                force: &mut $crate::effects::PairForce,
                sum: &mut $sums,
            ) {
                $(if let Some(effect) = &self.$name {
                    effect.pair(pair, force, &mut sum.$name);
                })*
            }

            #[inline]
            fn pair_heating<const D: usize>(
                &self,
                i: usize,
                particles: &$crate::particles::Particles<D>,
                sum: &$sums,
            ) -> f64 {
                let mut heating = 0.0;
                $(if let Some(effect) = &self.$name {
                    heating += effect.pair_heating(i, particles, &sum.$name);
                })*
                heating
            }

            fn has_source(&self) -> bool {
                false $(|| self.$name.as_ref().is_some_and(|effect| effect.has_source()))*
            }

            #[inline]
            fn source<const D: usize>(
                &self,
                i: usize,
                t: f64,
                particles: &$crate::particles::Particles<D>,
            ) -> $crate::effects::Source<D> {
                let mut source = $crate::effects::Source::default();
                $(if let Some(effect) = &self.$name {
                    source += effect.source(i, t, particles);
                })*
                source
            }

            fn record_pairs(&mut self, i: usize, sum: $sums) {
                $(if let Some(effect) = &mut self.$name {
                    effect.record_pairs(i, sum.$name);
                })*
            }

            #[inline]
            fn time_step<const D: usize>(
                &self,
                i: usize,
                particles: &$crate::particles::Particles<D>,
            ) -> f64 {
                let mut dt = f64::INFINITY;
                $(if let Some(effect) = &self.$name {
                    dt = dt.min(effect.time_step(i, particles));
                })*
                dt
            }

            #[inline]
            fn fault(&self, i: usize) -> Option<$crate::effects::Fault> {
                $(if let Some(fault) = self.$name.as_ref().and_then(|effect| effect.fault(i)) {
                    return Some(fault);
                })*
                None
            }

            fn fields(&self, out: &mut Vec<(String, Vec<f64>)>) {
                $(if let Some(effect) = &self.$name {
                    effect.fields(out);
                })*
            }

            fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
                $(if let Some(effect) = &self.$name {
                    effect.counters(out);
                })*
            }
        }
    };
}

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

        effect_set! {
            /// Every effect a scene can switch on, each present or not, run in
            /// the registry's order.
            pub struct Registered / RegisteredSums {
                $($name: <$spec as EffectSpec>::Effect),*
            }
        }

        impl EffectsSpec {
            /// The first rule a table breaks, as (`effects.<name>.<key>`, reason).
            pub fn validate(&self, context: &Context) -> Result<(), (String, String)> {
                $(if let Some(spec) = &self.$name {
                    spec.validate(context).map_err(|(key, reason)| {
                        (format!("effects.{}.{key}", stringify!($name)).trim_end_matches('.').to_string(), reason)
                    })?;
                })*
                self.check_drivers(context)?;
                self.check_columns(context)
            }

            /// Each material's reaction is advanced by one effect at most:
            /// two would each release its energy.
            fn check_drivers(&self, context: &Context) -> Result<(), (String, String)> {
                for material in 0..context.materials.len() {
                    let mut drivers = [$(
                        (stringify!($name), self.$name.as_ref().is_some_and(|spec| spec.advances(material, context))),
                    )*]
                    .into_iter()
                    .filter_map(|(name, drives)| drives.then_some(name));
                    if let (Some(first), Some(second)) = (drivers.next(), drivers.next()) {
                        return Err((
                            format!("effects.{second}"),
                            format!(
                                "`{}` is already driven by effects.{first}: a material's reaction has one model",
                                context.materials.name(material)
                            ),
                        ));
                    }
                }
                Ok(())
            }

            /// Every output column is one effect's: a species named like
            /// another effect's field would hide it in the snapshots.
            fn check_columns(&self, context: &Context) -> Result<(), (String, String)> {
                let built = self.build(context);
                let mut owners: Vec<(String, &str)> = Vec::new();
                $(if let Some(effect) = &built.$name {
                    let mut fields = Vec::new();
                    $crate::effects::Effect::fields(effect, &mut fields);
                    for (column, _) in fields {
                        if let Some((_, owner)) = owners.iter().find(|(c, _)| *c == column) {
                            return Err((
                                format!("effects.{}", stringify!($name)),
                                format!("its output column `{column}` is also a column of effects.{owner}: rename one"),
                            ));
                        }
                        owners.push((column, stringify!($name)));
                    }
                })*
                Ok(())
            }

            /// Reads the files the switched-on effects' tables name, each
            /// through `read` (the scene loader's); an error in the scene
            /// itself is keyed `effects.<name>.<key>`.
            pub fn load_files(&mut self, read: &ReadFile) -> Result<(), FileError> {
                $(if let Some(spec) = &mut self.$name {
                    spec.load_files(read).map_err(|e| match e.file.as_os_str().is_empty() {
                        true => FileError { key: format!("effects.{}.{}", stringify!($name), e.key), ..e },
                        false => e,
                    })?;
                })*
                Ok(())
            }

            /// Whether a switched-on effect advances material `material`'s reaction.
            pub fn advances(&self, material: usize, context: &Context) -> bool {
                false $(|| self.$name.as_ref().is_some_and(|spec| spec.advances(material, context)))*
            }

            /// The switched-on effects, built from their validated tables.
            pub fn build(&self, context: &Context) -> Registered {
                Registered {
                    $($name: self.$name.as_ref().map(|spec| spec.build(context)),)*
                }
            }
        }
    };
}
