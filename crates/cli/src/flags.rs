//! Which `--pipeline` takes which flag, and the one-line message for a flag in the wrong place.

use crate::args::{Pipeline, RenderArgs};

/// The pipelines that take each render flag that is not for every pipeline.
const FLAG_PIPELINES: &[(&str, &[Pipeline])] = {
    use Pipeline::{
        Distributed as D, Path as P, Photon as PM, Radiosity as R, RadiosityTrace as RT,
        Whitted as W,
    };
    &[
        ("--adaptive", &[W, D]),
        ("--adaptive-threshold", &[W, D]),
        ("--adaptive-depth", &[W, D]),
        ("--ray-tree", &[W, D, P]),
        ("--part", &[W, D, RT, P, PM]),
        ("--split", &[W, D, RT, P, PM]),
        ("--max-depth", &[W, D, RT, P, PM]),
        ("--min-weight", &[W, D, RT]),
        ("--fresnel", &[W, D, RT, P, PM]),
        ("--light-samples", &[D, RT, P, PM]),
        ("--rr-depth", &[P, PM]),
        ("--rr-threshold", &[P, PM]),
        ("--direct", &[D, RT, P, PM]),
        ("--light-selection", &[D, RT, P, PM]),
        ("--emitter-sampling", &[D, RT, P, PM]),
        ("--aperture-radius", &[D, RT, P, PM]),
        ("--focus-distance", &[D, RT, P, PM]),
        ("--shutter", &[D, RT, P, PM]),
        ("--photons", &[PM]),
        ("--radius", &[PM]),
        ("--alpha", &[PM]),
        ("--no-caustics", &[RT]),
        ("--caustic-photons", &[RT]),
        ("--patch-area", &[R, RT]),
        ("--patches", &[R, RT]),
        ("--form-factors", &[R, RT]),
        ("--hemicube-resolution", &[R, RT]),
        ("--ff-rays", &[R, RT]),
        ("--raycast-emitters", &[R, RT]),
        ("--ff-points", &[R, RT]),
        ("--solver", &[R, RT]),
        ("--tolerance", &[R, RT]),
        ("--max-iterations", &[R, RT]),
        ("--no-reciprocity", &[R, RT]),
        ("--hierarchical", &[R, RT]),
        ("--hr-tolerance", &[R, RT]),
        ("--hr-source-tolerance", &[R, RT]),
        ("--hr-min-area", &[R, RT]),
        ("--no-contact-lines", &[R, RT]),
        ("--radiosity-out", &[R, RT]),
    ]
};

impl RenderArgs {
    /// Checks that every flag given is one `--pipeline` takes: otherwise one line naming the
    /// flags and the pipelines that take them, e.g. `--light-samples needs --pipeline
    /// distributed, radiosity-trace, path or photon, not --pipeline whitted`.
    pub(crate) fn check_pipeline(&self) -> Result<(), String> {
        let given: Vec<&str> = self
            .tracer_flags()
            .into_iter()
            .chain(self.radiosity_flags())
            .collect();
        let mut groups: Vec<(&[Pipeline], Vec<&str>)> = Vec::new();
        for (flag, takers) in FLAG_PIPELINES {
            if !given.contains(flag) || takers.contains(&self.pipeline) {
                continue;
            }
            match groups.iter_mut().find(|(t, _)| t == takers) {
                Some((_, flags)) => flags.push(flag),
                None => groups.push((takers, vec![flag])),
            }
        }
        if groups.is_empty() {
            return Ok(());
        }
        let parts: Vec<String> = groups
            .iter()
            .map(|(takers, flags)| {
                let names: Vec<&str> = takers.iter().map(|p| p.name()).collect();
                let names = match names.split_last() {
                    Some((last, [])) => (*last).to_string(),
                    Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
                    None => String::new(),
                };
                let verb = if flags.len() == 1 { "needs" } else { "need" };
                format!("{} {verb} --pipeline {names}", flags.join(", "))
            })
            .collect();
        let hint = match self.pipeline {
            Pipeline::Whitted => {
                " (Whitted has a pinhole camera, no shutter and no area-light sampling)"
            }
            _ => "",
        };
        Err(format!(
            "{}, not --pipeline {}{hint}",
            parts.join("; "),
            self.pipeline.name()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::args::{Cli, Command};
    use clap::Parser as _;

    /// Every flag `tracer_flags` and `radiosity_flags` report is in `FLAG_PIPELINES` (or is
    /// for every pipeline), and every flag of the table is reported when given.
    #[test]
    fn the_flag_table_covers_every_flag() {
        let every = [
            "strahl",
            "render",
            "--spp",
            "2",
            "--pattern",
            "grid",
            "--adaptive",
            "--adaptive-threshold",
            "0.1",
            "--adaptive-depth",
            "2",
            "--max-depth",
            "2",
            "--min-weight",
            "0.1",
            "--fresnel",
            "--ray-tree",
            "0,0",
            "--light-samples",
            "2",
            "--rr-depth",
            "2",
            "--rr-threshold",
            "0.5",
            "--direct",
            "mis",
            "--light-selection",
            "tree",
            "--emitter-sampling",
            "area",
            "--aperture-radius",
            "1",
            "--focus-distance",
            "1",
            "--shutter",
            "0,1",
            "--patches",
            "9",
            "--form-factors",
            "raycast",
            "--hemicube-resolution",
            "8",
            "--ff-rays",
            "8",
            "--raycast-emitters",
            "--ff-points",
            "2",
            "--solver",
            "jacobi",
            "--tolerance",
            "0.1",
            "--max-iterations",
            "2",
            "--no-reciprocity",
            "--hierarchical",
            "--hr-tolerance",
            "0.1",
            "--hr-source-tolerance",
            "0.01",
            "--hr-min-area",
            "0.001",
            "--no-contact-lines",
            "--radiosity-out",
            "m.ply",
            "--part",
            "0/2",
            "--split",
            "tiles",
            "--photons",
            "9",
            "--radius",
            "1",
            "--alpha",
            "0.5",
            "--no-caustics",
            "--caustic-photons",
            "9",
        ];
        let Command::Render(a) = Cli::try_parse_from(every).expect("parses").command else {
            panic!("not render");
        };
        let given: Vec<&str> = a
            .tracer_flags()
            .into_iter()
            .chain(a.radiosity_flags())
            .collect();
        for flag in &given {
            let everywhere = ["--spp", "--pattern"].contains(flag);
            let listed = FLAG_PIPELINES.iter().any(|(f, _)| f == flag);
            assert!(everywhere != listed, "{flag}: in the table {listed}");
        }
        for (flag, _) in FLAG_PIPELINES {
            // --patch-area conflicts with --patches: the one not given above.
            assert!(
                given.contains(flag) || *flag == "--patch-area",
                "{flag} is never reported"
            );
        }
    }
}
