//! The tally reader against damaged bytes: random mutations, truncations and garbage must
//! be refused with an error, never a panic or an unbounded allocation (proptest).

#[cfg(test)]
mod tests {
    use crate::tally::file::{TallyFile, TallyHeader};
    use crate::tally::{FixedScale, RunTally};
    use proptest::prelude::*;

    fn sample() -> Vec<u8> {
        let mut t = RunTally::new(4, 3, 2, FixedScale::for_run(1.0, 100, 1e18));
        t.sum[5] = 12345;
        t.photons = 100;
        t.batch_ranges = vec![(0, 1)];
        let header = TallyHeader {
            fluoray_version: "0".into(),
            scene_name: "s".into(),
            scene_hash: "h".into(),
            config_toml: "x = 1".into(),
            config_dir: "/".into(),
            grid_lo_nm: 400.0,
            grid_hi_nm: 500.0,
            grid_bins: 4,
            detectors: vec!["d".into()],
            layout_digest: "l".into(),
            config_hash: "c".into(),
            seed: 1,
            photons_total: 100,
            batch_size: 100,
            block_photons: 4,
            estimator: "polychromatic".into(),
            max_bounces: 1000,
            roulette_weight: 1e-3,
            roulette_survival: 0.1,
            engine: "pipeline".into(),
            shard_index: 0,
            shard_count: 1,
            assigned_batches: (0, 1),
            photons_traced: 100,
            wall_s: 1.0,
            parts: vec![crate::tally::file::TracePart {
                shard_index: 0,
                shard_count: 1,
                threads: 2,
                wall_s: 1.0,
                photons: 100,
            }],
        };
        TallyFile { header, tally: t }.to_bytes().unwrap()
    }

    #[test]
    fn a_valid_file_round_trips() {
        let b = sample();
        let f = TallyFile::from_bytes(&b).unwrap();
        assert_eq!(f.tally.sum[5], 12345);
        assert_eq!(f.to_bytes().unwrap(), b);
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

        #[test]
        fn mutated_bytes_are_refused_not_panicked(pos in 0usize..4096, xor in 1u8..=255, cut in 0usize..4096) {
            let mut b = sample();
            let p = pos % b.len();
            b[p] ^= xor;
            prop_assert!(TallyFile::from_bytes(&b).is_err());
            let b = sample();
            let c = cut % b.len();
            prop_assert!(TallyFile::from_bytes(&b[..c]).is_err());
        }

        #[test]
        fn garbage_is_refused(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
            prop_assert!(TallyFile::from_bytes(&bytes).is_err());
        }

        // past the checksum, the decoder itself must survive any payload
        #[test]
        fn the_decoder_survives_any_payload(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
            let _ = crate::tally::codec::decode::<TallyFile>(&bytes);
        }
    }
}
