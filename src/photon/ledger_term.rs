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
pub const LEDGER_LEN: usize = 16;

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
}

/// The terms that are flows, not fates: power leaving fluorescent surfaces, reflected or
/// transmitted (docs/model.md, "Fluorescent surfaces"). They stay out of the energy balance
/// (the power goes on and is booked again where it ends), and they come after every term
/// of a scene without them (only `DispersionCollapses` follows), so that
/// `LedgerTerm::SurfaceReflected as usize` counts the terms before them.
pub const SURFACE_FLOWS: [LedgerTerm; 2] =
    [LedgerTerm::SurfaceReflected, LedgerTerm::SurfaceTransmitted];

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
