//! The Hock–Schittkowski problems of `stride::models::hs` as a registry: each problem's name,
//! its published reference values and a constructor of its `Box<dyn Nlp>`.
//!
//! [`SCALABLE`] holds instances of the large sparse families at benchmark sizes.
//!
//! The registry is a crate of its own so that the generic model code of the problems is
//! compiled once, here, for every test that runs the set and for `stride bench`, and not into
//! the stride library. Each model is erased ([`ErasedModel`]): only its element functions are
//! compiled here, at the dual types its derivatives use, and `ModelNlp` with the derivative
//! drivers is stride-core's, compiled once for all of them (the crate: 21 MB and 83 s before,
//! 6 MB and about 30 s after). The registries are `static`s, not `const`s: a `const` is copied
//! into every crate that names it, and the constructors it points at, being generic, were
//! instantiated again in each (88 copies of the derivative code in the library).

use stride_core::models::hs::*;
use stride_core::models::{
    Brachistochrone, ChainedRosenbrock, EllipticControl, HangingChain, MinimalSurface,
};
use stride_core::nlp::{DerivativeMode, ErasedModel, ModelError, Nlp};

pub mod cops;

/// One problem of the set: its name, its published reference values, and its model turned into
/// an [`Nlp`].
#[derive(Clone, Copy)]
pub struct Problem {
    /// The name, `"hsKKK"`.
    pub name: &'static str,
    /// The published reference values.
    pub reference: Reference,
    build: fn(DerivativeMode) -> Result<Box<dyn Nlp + Send + Sync>, ModelError>,
}

impl Problem {
    /// The problem with exact derivatives.
    pub fn nlp(&self) -> Box<dyn Nlp + Send + Sync> {
        self.nlp_with(DerivativeMode::Exact)
            .expect("every problem of the set is a valid model (tests/solver/hs_transcription.rs)")
    }

    /// The problem with derivatives computed as `mode` says.
    pub fn nlp_with(&self, mode: DerivativeMode) -> Result<Box<dyn Nlp + Send + Sync>, ModelError> {
        (self.build)(mode)
    }
}

impl std::fmt::Debug for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Problem")
            .field("name", &self.name)
            .field("reference", &self.reference)
            .finish()
    }
}

fn build<M: stride_core::nlp::Model + Default + Send + Sync + 'static>(
    mode: DerivativeMode,
) -> Result<Box<dyn Nlp + Send + Sync>, ModelError> {
    ErasedModel::new(M::default()).into_nlp(mode)
}

/// Declares the registry: [`PROBLEMS`] in name order.
macro_rules! registry {
    ($($label:literal => $ty:ident),* $(,)?) => {
        /// Every problem of the set, in name order.
        pub static PROBLEMS: &[Problem] = &[$(
            Problem { name: $label, reference: $ty::REFERENCE, build: build::<$ty> },
        )*];
    };
}

/// One instance of a scalable family: its name (with its size) and its constructor.
#[derive(Clone, Copy)]
pub struct Scalable {
    /// The name, e.g. `"brachistochrone-2000"`.
    pub name: &'static str,
    build: fn(DerivativeMode) -> Result<Box<dyn Nlp + Send + Sync>, ModelError>,
}

impl Scalable {
    /// The instance with derivatives computed as `mode` says.
    pub fn nlp_with(&self, mode: DerivativeMode) -> Result<Box<dyn Nlp + Send + Sync>, ModelError> {
        (self.build)(mode)
    }
}

fn boxed<M: stride_core::nlp::Model + Send + Sync + 'static>(
    model: M,
    mode: DerivativeMode,
) -> Result<Box<dyn Nlp + Send + Sync>, ModelError> {
    ErasedModel::new(model).into_nlp(mode)
}

/// The scalable families at sizes that solve in well under a second each with the default
/// interior-point method.
pub static SCALABLE: &[Scalable] = &[
    Scalable {
        name: "brachistochrone-2000",
        build: |mode| boxed(Brachistochrone::new(2000), mode),
    },
    Scalable {
        name: "minimal-surface-30",
        build: |mode| boxed(MinimalSurface { cells: 30 }, mode),
    },
    Scalable {
        name: "elliptic-control-30",
        build: |mode| boxed(EllipticControl::new(30), mode),
    },
    Scalable {
        name: "chained-rosenbrock-1000",
        build: |mode| boxed(ChainedRosenbrock { n: 1000 }, mode),
    },
    Scalable {
        name: "hanging-chain-100",
        build: |mode| {
            let chain = HangingChain::new(100, 1.5).expect("a valid chain");
            boxed(chain, mode)
        },
    },
];

/// The problem called `name`.
pub fn find(name: &str) -> Option<&'static Problem> {
    PROBLEMS.iter().find(|p| p.name == name)
}

registry! {
    "hs001" => Hs001,
    "hs002" => Hs002,
    "hs003" => Hs003,
    "hs004" => Hs004,
    "hs005" => Hs005,
    "hs006" => Hs006,
    "hs007" => Hs007,
    "hs008" => Hs008,
    "hs009" => Hs009,
    "hs010" => Hs010,
    "hs011" => Hs011,
    "hs012" => Hs012,
    "hs013" => Hs013,
    "hs014" => Hs014,
    "hs015" => Hs015,
    "hs016" => Hs016,
    "hs017" => Hs017,
    "hs018" => Hs018,
    "hs019" => Hs019,
    "hs020" => Hs020,
    "hs021" => Hs021,
    "hs022" => Hs022,
    "hs023" => Hs023,
    "hs024" => Hs024,
    "hs026" => Hs026,
    "hs027" => Hs027,
    "hs028" => Hs028,
    "hs029" => Hs029,
    "hs030" => Hs030,
    "hs031" => Hs031,
    "hs032" => Hs032,
    "hs033" => Hs033,
    "hs034" => Hs034,
    "hs035" => Hs035,
    "hs036" => Hs036,
    "hs037" => Hs037,
    "hs038" => Hs038,
    "hs039" => Hs039,
    "hs040" => Hs040,
    "hs041" => Hs041,
    "hs042" => Hs042,
    "hs043" => Hs043,
    "hs044" => Hs044,
    "hs045" => Hs045,
    "hs046" => Hs046,
    "hs047" => Hs047,
    "hs048" => Hs048,
    "hs049" => Hs049,
    "hs050" => Hs050,
    "hs051" => Hs051,
    "hs052" => Hs052,
    "hs053" => Hs053,
    "hs055" => Hs055,
    "hs056" => Hs056,
    "hs057" => Hs057,
    "hs060" => Hs060,
    "hs061" => Hs061,
    "hs062" => Hs062,
    "hs063" => Hs063,
    "hs064" => Hs064,
    "hs065" => Hs065,
    "hs066" => Hs066,
    "hs071" => Hs071,
    "hs072" => Hs072,
    "hs073" => Hs073,
    "hs074" => Hs074,
    "hs076" => Hs076,
    "hs077" => Hs077,
    "hs078" => Hs078,
    "hs079" => Hs079,
    "hs080" => Hs080,
    "hs081" => Hs081,
    "hs083" => Hs083,
    "hs093" => Hs093,
    "hs100" => Hs100,
    "hs104" => Hs104,
    "hs108" => Hs108,
    "hs110" => Hs110,
    "hs112" => Hs112,
    "hs113" => Hs113,
    "hs114" => Hs114,
    "hs118" => Hs118,
}
