//! Mitsuba 3 in the same run: one `tools/peers/mitsuba_cornell.py --serve` process, warmed up
//! per sample count (its kernels are compiled before timing), asked for renders between
//! strahl's (the distributed and the path benches share it).

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use strahl::scene::Image;

/// A running Mitsuba server (`path` integrator of `--depth` D: 2 the direct light, 64 or −1
/// every bounce; the Cornell box or the caustic scene, 2 threads).
pub(crate) struct Mitsuba {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    /// Its `ready` line (versions, threads).
    pub(crate) banner: String,
}

impl Mitsuba {
    /// Starts the server with the path integrator's `max_depth` on the Cornell box at
    /// 256 × 256; `None` (with the reason printed) if Python or Mitsuba is missing.
    #[allow(dead_code)]
    pub(crate) fn start(depth: i32) -> Option<Self> {
        Self::start_scene(depth, "cornell", 256)
    }

    /// [`Mitsuba::start`] with the script's `--scene` (`cornell` or `caustic`) at `res` ×
    /// `res`.
    pub(crate) fn start_scene(depth: i32, scene: &str, res: u32) -> Option<Self> {
        let script = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tools/peers/mitsuba_cornell.py"
        );
        let mut child = match Command::new("python3")
            .args([
                script,
                "--depth",
                &depth.to_string(),
                "--threads",
                "2",
                "--scene",
                scene,
                "--res",
                &res.to_string(),
                "--serve",
            ])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
        {
            Ok(c) => c,
            Err(e) => {
                println!("Mitsuba 3: python3 did not start ({e}); comparison skipped.");
                return None;
            }
        };
        let stdin = child.stdin.take()?;
        let mut stdout = BufReader::new(child.stdout.take()?);
        let mut banner = String::new();
        if stdout.read_line(&mut banner).ok()? == 0 || !banner.starts_with("ready") {
            println!(
                "Mitsuba 3: the server did not start (see tools/peers/README.md to install \
                 it); comparison skipped."
            );
            let _ = child.wait();
            return None;
        }
        Some(Self {
            child,
            stdin,
            stdout,
            banner: banner.trim().to_string(),
        })
    }

    /// Renders `spp` samples per pixel with `seed`: the image and its wall seconds (the
    /// server's own timer around `mi.render` and forcing the result).
    pub(crate) fn render(&mut self, spp: u32, seed: u64) -> (Image, f64) {
        let out = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/target/peers/bench_mitsuba.exr"
        );
        writeln!(self.stdin, "{spp} {seed} {out}").expect("write to the Mitsuba server");
        self.stdin.flush().expect("flush");
        let mut line = String::new();
        self.stdout
            .read_line(&mut line)
            .expect("read the Mitsuba server");
        let mut f = line.split_whitespace();
        assert_eq!(f.next(), Some("ok"), "Mitsuba server: {line}");
        let wall: f64 = f.next().and_then(|s| s.parse().ok()).expect("wall time");
        let image = strahl::io::image::read_exr(out).expect("Mitsuba's EXR");
        (image, wall)
    }
}

impl Drop for Mitsuba {
    fn drop(&mut self) {
        let _ = writeln!(self.stdin);
        let _ = self.child.wait();
    }
}
