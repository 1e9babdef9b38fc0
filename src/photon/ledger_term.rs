//! The energy ledger's vocabulary: every term a photon books (power, photon rate, event
//! counts), named once. The photon's own ledger row (`exits::BatchLedger`) and the run
//! tally's sums (`tally::moments`) are both indexed by `LedgerTerm` (docs/model.md, "The
//! energy ledger").

/// Define the ledger's terms once: variant, stored name and unit, in storage order. The
/// enum, `LedgerTerm::ALL`, the names and the units all come from this one list.
macro_rules! ledger_terms {
    ($($term:ident => $name:literal, $unit:ident;)*) => {
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum LedgerTerm {
            $($term,)*
        }

        impl LedgerTerm {
            /// Every term, in storage order.
            pub const ALL: [LedgerTerm; LEDGER_LEN] = [$(LedgerTerm::$term,)*];

            /// The term's name in summaries and validation cases.
            pub const fn name(self) -> &'static str {
                match self {
                    $(LedgerTerm::$term => $name,)*
                }
            }

            pub const fn unit(self) -> LedgerUnit {
                match self {
                    $(LedgerTerm::$term => LedgerUnit::$unit,)*
                }
            }
        }
    };
}

/// Number of ledger terms.
pub const LEDGER_LEN: usize = 21;

/// What a ledger term counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LedgerUnit {
    /// Power, W: the terms of the energy balance.
    Power,
    /// Photon rate, photons/s.
    PhotonRate,
    /// Events (segments, collisions).
    Count,
}

ledger_terms! {
    Emitted => "emitted_w", Power;
    Escaped => "escaped_w", Power;
    Absorbed => "absorbed_w", Power;
    Heat => "heat_w", Power;
    RouletteKilled => "roulette_killed_w", Power;
    RouletteGained => "roulette_gained_w", Power;
    Lost => "lost_w", Power;
    ReweightGained => "reweight_gained_w", Power;
    ReweightLost => "reweight_lost_w", Power;
    EmittedPhotons => "emitted_photons_per_s", PhotonRate;
    EscapedPhotons => "escaped_photons_per_s", PhotonRate;
    Collisions => "collisions", Count;
    Segments => "segments", Count;
    SurfaceReflected => "surface_reflected_w", Power;
    SurfaceTransmitted => "surface_transmitted_w", Power;
    DispersionCollapses => "dispersion_collapses", Count;
    HeatHost => "heat_host_w", Power;
    HeatQuantumYield => "heat_quantum_yield_w", Power;
    HeatStokes => "heat_stokes_w", Power;
    ReflectedBeforeEntering => "reflected_before_entering_w", Power;
    EscapedUntouched => "escaped_untouched_w", Power;
}

/// The terms that are flows, not fates: power leaving fluorescent surfaces, reflected or
/// transmitted (docs/model.md, "Fluorescent surfaces"). They stay out of the energy balance
/// (the power goes on and is booked again where it ends), and they come after every term
/// of a scene without them (only `DispersionCollapses` follows), so that
/// `LedgerTerm::SurfaceReflected as usize` counts the terms before them.
pub const SURFACE_FLOWS: [LedgerTerm; 2] =
    [LedgerTerm::SurfaceReflected, LedgerTerm::SurfaceTransmitted];

/// The terms of the loss split (docs/model.md, "The LSC loss split"), booked only where a
/// box_faces detector reads them (`RunSettings::loss_split`): heat_w in three parts (host
/// absorption; fluorophore absorption not re-emitted, the quantum-yield loss; the Stokes
/// shift of what is re-emitted), and two flows: power reflected off a body before the packet
/// met anything, and power leaving the scene having met nothing. Like the surface flows they
/// stay out of the energy balance and come after its terms.
pub const LOSS_SPLIT: [LedgerTerm; 5] = [
    LedgerTerm::HeatHost,
    LedgerTerm::HeatQuantumYield,
    LedgerTerm::HeatStokes,
    LedgerTerm::ReflectedBeforeEntering,
    LedgerTerm::EscapedUntouched,
];

/// Names of the ledger's terms, in storage order.
pub const LEDGER_TERMS: [&str; LEDGER_LEN] = {
    let mut names = [""; LEDGER_LEN];
    let mut i = 0;
    while i < LEDGER_LEN {
        names[i] = LedgerTerm::ALL[i].name();
        i += 1;
    }
    names
};
