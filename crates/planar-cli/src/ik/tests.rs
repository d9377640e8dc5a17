//! The chunks against the csv reader: the same output, or the same
//! message, for any file, any chunk size, any thread count and any buffer.

use std::io::BufWriter;
use std::path::{Path, PathBuf};

use proptest::prelude::*;

use super::chunks::{self, Sizes};
use super::spool::MAX_LINE;
use super::*;

fn paper() -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/robots/paper-5dof.toml");
    Robot::load(path).expect("the paper robot loads")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("planar-ik-chunks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir.join(name)
}

/// A sink that holds its text back like standard output (not a temporary
/// file), written to `path`.
fn held(path: &Path) -> Sink {
    let file = std::fs::File::create(path).expect("an output file");
    Sink::Direct(BufWriter::new(file), path.to_path_buf())
}

fn job<'a>(robot: &Robot, pose: bool, shown: &'a Path) -> Job<'a> {
    let columns: &'static [&'static str] = if pose {
        &["x", "y", "phi_deg"]
    } else {
        &["x", "y"]
    };
    let mut header = String::from("status");
    for i in 1..=robot.dof() {
        header.push_str(&format!(",q{i}"));
    }
    header.push('\n');
    Job {
        robot: robot.clone(),
        solver: Solver::new(robot),
        seed: None,
        columns,
        header,
        shown,
        out: None,
    }
}

/// The output (or the message) of a run: `fast` through the chunks, else
/// through the csv reader alone; `private`, into a temporary file.
fn outcome(
    job: &Job<'_>,
    input: &Path,
    fast: Option<(Sizes, usize)>,
    private: bool,
) -> Result<Vec<u8>, String> {
    let out = scratch(&format!(
        "out-{}-{}.csv",
        fast.is_some(),
        std::thread::current()
            .name()
            .unwrap_or("t")
            .replace("::", "-")
    ));
    let _ = std::fs::remove_file(&out);
    let sink = || {
        if private {
            Sink::open(Some(&out)).expect("a temporary output")
        } else {
            held(&out)
        }
    };
    let run = || -> Result<(), Failure> {
        if let Some((sizes, threads)) = fast {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a pool");
            if pool.install(|| chunks::run(job, input, sink(), sizes))? {
                return Ok(());
            }
        }
        serial::run(job, input, false, sink())
    };
    match run() {
        Ok(()) => Ok(std::fs::read(&out).expect("the output")),
        Err(f) => {
            // Nothing reaches the destination before an error.
            let written = std::fs::read(&out).unwrap_or_default();
            assert!(written.is_empty(), "written before the error: {written:?}");
            Err(f.message)
        }
    }
}

/// Valid lines: rows (reachable or not) and blank lines of every kind.
fn clean_line() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        8 => Just(b"81.2017,88.6496,-30".to_vec()),
        4 => Just(b" 60.5 , 20 ,\t10 ".to_vec()),
        3 => Just(b"500,0,0".to_vec()),
        2 => Just(Vec::new()),
        2 => Just(b"   ".to_vec()),
        1 => Just(b"\t".to_vec()),
        1 => Just("\u{feff}".as_bytes().to_vec()),
        1 => Just(vec![b' '; MAX_LINE]),
    ]
}

/// Lines of a target file: valid lines, the flaws the messages name, and
/// what only the csv reader reads.
fn line() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        20 => clean_line(),
        1 => Just("\u{feff}1,2,3".as_bytes().to_vec()),
        1 => Just(b"1,abc,3".to_vec()),
        1 => Just(b"1,2".to_vec()),
        1 => Just(b"1,2,3,4".to_vec()),
        1 => Just(b",,".to_vec()),
        1 => Just(b"nan,1,2".to_vec()),
        1 => Just(b"x,y,phi_deg".to_vec()),
        1 => Just(b"\"81.2017\",88.6496,-30".to_vec()),
        1 => Just(b"\"1,\n2\",3".to_vec()),
        1 => Just(b"1,2\r3,4".to_vec()),
        1 => Just(b"\xff1,2,3".to_vec()),
        1 => Just(vec![b'1'; MAX_LINE + 1]),
    ]
}

fn header_line() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        8 => Just(b"x,y,phi_deg".to_vec()),
        1 => Just(b" x , y ,phi_deg ".to_vec()),
        1 => Just("\u{feff}x,y,phi_deg".as_bytes().to_vec()),
        1 => Just(b"\"x\",y,phi_deg".to_vec()),
        1 => Just(b"x,y".to_vec()),
        1 => Just(b"x,y,phi_deg,".to_vec()),
    ]
}

fn file() -> impl Strategy<Value = Vec<u8>> {
    (
        proptest::collection::vec(prop_oneof![Just(Vec::new()), Just(b"  ".to_vec())], 0..3),
        header_line(),
        prop_oneof![
            proptest::collection::vec(clean_line(), 0..40),
            proptest::collection::vec(line(), 0..40),
        ],
        proptest::collection::vec(any::<bool>(), 44),
        any::<bool>(),
    )
        .prop_map(|(before, header, rows, crlf, last_ended)| {
            let mut text = Vec::new();
            let count = before.len() + 1 + rows.len();
            for (i, line) in before.iter().chain([&header]).chain(&rows).enumerate() {
                text.extend_from_slice(line);
                if i + 1 < count || last_ended {
                    text.extend_from_slice(if crlf[i % crlf.len()] { b"\r\n" } else { b"\n" });
                }
            }
            text
        })
}

use planar_kinematics::proptest_cases as cases;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(32)))]

    #[test]
    fn chunks_read_every_file_as_the_csv_reader_does(
        text in file(),
        block in 1usize..400,
        buffer in 0usize..3000,
        threads in 1usize..4,
        private in any::<bool>(),
    ) {
        let robot = paper();
        let input = scratch(&format!(
            "in-{}.csv",
            std::thread::current().name().unwrap_or("t").replace("::", "-")
        ));
        std::fs::write(&input, &text).expect("the input");
        let job = job(&robot, true, Path::new("targets.csv"));
        let csv = outcome(&job, &input, None, private);
        let fast = outcome(&job, &input, Some((Sizes { block, buffer }, threads)), private);
        prop_assert_eq!(fast, csv, "{:?}", String::from_utf8_lossy(&text));
    }
}

/// Position targets and many chunks: the same bytes as the csv reader.
#[test]
fn position_rows_across_many_chunks() {
    let robot = paper();
    let mut text = String::from("x,y\n");
    for i in 0..500 {
        let a = f64::from(i) * 0.05;
        text.push_str(&format!("{},{}\n", 120.0 * a.cos(), 90.0 * a.sin()));
    }
    let input = scratch("position.csv");
    std::fs::write(&input, &text).expect("the input");
    let job = job(&robot, false, Path::new("position.csv"));
    let csv = outcome(&job, &input, None, false).expect("valid rows");
    for (block, buffer, threads) in [(64, 0, 3), (1000, 5000, 2), (1 << 17, 1 << 26, 1)] {
        let fast = outcome(
            &job,
            &input,
            Some((Sizes { block, buffer }, threads)),
            false,
        );
        assert_eq!(fast.as_ref(), Ok(&csv), "block {block}, buffer {buffer}");
    }
    assert_eq!(csv.iter().filter(|&&b| b == b'\n').count(), 501);
}

/// `push_display` writes what `{}` writes, on random bit patterns and on
/// the values joint rows take.
#[test]
fn numbers_are_written_as_display_writes_them() {
    // xorshift64*: bit patterns, no generator crate needed.
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        state.wrapping_mul(0x2545_f491_4f6c_dd1d)
    };
    let check = |v: f64| {
        let mut out = String::new();
        push_display(&mut out, v);
        assert_eq!(out, format!("{v}"), "{v:e}");
    };
    for v in [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.1,
        1e-5,
        1e-7,
        1.5e-7,
        1e15,
        1e16,
        1.25e16,
        1e17,
        123456789.0,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        -2.5e-310,
        70.0,
        69.99999999999999,
        f64::INFINITY,
        f64::NAN,
    ] {
        check(v);
    }
    for _ in 0..200_000 {
        let bits = next();
        check(f64::from_bits(bits));
        // A uniform value in [-360, 360) and its radian round trip.
        let degrees = (bits >> 11) as f64 / (1u64 << 53) as f64 * 720.0 - 360.0;
        check(degrees);
        check(degrees.to_radians().to_degrees());
        let scale = (next() % 60) as i32 - 30;
        check(degrees * 10f64.powi(scale));
    }
}
