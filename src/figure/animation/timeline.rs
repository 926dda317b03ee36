//! When each frame is: how the frames of an animation are shared between its stages, and
//! which iterations of the event log each growth frame shows.

use crate::planner::{Event, EventLog};

/// Fewest frames an animation has (the first shows the empty map, the last the figure).
pub const MIN_FRAMES: usize = 2;
/// Most frames an animation has.
pub const MAX_FRAMES: usize = 10_000;

/// What a frame shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stage {
    /// The trees after the first `events` events of the log (0: only the map, start and
    /// goal); `step` is the iteration (or event) whose sample and extension are drawn.
    Grow {
        /// Events applied.
        events: usize,
        /// Events of the latest iteration start here (its sample, extension, pull).
        latest: usize,
    },
    /// The final tree and the raw path drawn up to this share of its length.
    Path(f64),
    /// The raw path's nodes that pruning removes dropping away (0 … 1).
    Prune(f64),
    /// The B-spline drawn up to this share of its length (arms: the arm moving along it).
    Spline(f64),
    /// The still figure.
    Hold,
}

/// The shares of the frames between the first and the last: growth, raw path, pruning,
/// B-spline; the rest holds the final figure.
pub const SHARES: [f64; 4] = [0.55, 0.08, 0.10, 0.15];

/// Where the iterations of `log` begin: the index of each `Sample` event, or, for a log
/// without samples (one rebuilt from a tree), of each event.
pub fn steps(log: &EventLog) -> Vec<usize> {
    let samples: Vec<usize> = log
        .events
        .iter()
        .enumerate()
        .filter(|(_, e)| matches!(e, Event::Sample(_)))
        .map(|(i, _)| i)
        .collect();
    if samples.is_empty() {
        (0..log.events.len()).collect()
    } else {
        samples
    }
}

/// The stage of every one of `frames` frames (at least [`MIN_FRAMES`]): the first shows
/// the map, start and goal; growth frames spread the iterations evenly (several per frame
/// when there are more iterations than frames, the same iteration repeated when there are
/// fewer); with a path, the raw path, pruning and the B-spline follow; the last frames hold
/// the still figure.
pub fn stages(frames: usize, log: &EventLog, solved: bool) -> Vec<Stage> {
    let frames = frames.max(MIN_FRAMES);
    let inner = frames - 2;
    let share = |s: f64| (inner as f64 * s).floor() as usize;
    let (mut grow, path, prune, spline) = if solved {
        (
            share(SHARES[0]),
            share(SHARES[1]),
            share(SHARES[2]),
            share(SHARES[3]),
        )
    } else {
        (share(SHARES.iter().sum()), 0, 0, 0)
    };
    if grow == 0 && inner > path + prune + spline {
        grow = 1;
    }
    let hold = inner - grow - path - prune - spline;
    let starts = steps(log);
    let n = starts.len();
    let total = log.events.len();
    let mut out = Vec::with_capacity(frames);
    out.push(Stage::Grow {
        events: 0,
        latest: 0,
    });
    for j in 1..=grow {
        // Iterations 0..k are complete: every event before iteration k's start.
        let k = (j * n).div_ceil(grow);
        let events = if k >= n { total } else { starts[k] };
        let latest = if k == 0 { 0 } else { starts[k - 1] };
        out.push(Stage::Grow { events, latest });
    }
    let frac = |i: usize, m: usize| (i + 1) as f64 / m as f64;
    out.extend((0..path).map(|i| Stage::Path(frac(i, path))));
    out.extend((0..prune).map(|i| Stage::Prune(frac(i, prune))));
    out.extend((0..spline).map(|i| Stage::Spline(frac(i, spline))));
    out.extend(std::iter::repeat_n(Stage::Hold, hold + 1));
    out
}

/// Milliseconds from the start of the animation to the start of frame `k` at `fps`.
pub fn frame_start_ms(k: usize, fps: f64) -> u64 {
    (k as f64 * 1000.0 / fps).round() as u64
}

/// The delay of every frame in milliseconds: their sum is the duration, rounded once.
pub fn delays_ms(frames: usize, fps: f64) -> Vec<u64> {
    (0..frames)
        .map(|k| frame_start_ms(k + 1, fps) - frame_start_ms(k, fps))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(iterations: usize) -> EventLog {
        let mut events = Vec::new();
        for i in 0..iterations {
            events.push(Event::Sample(vec![0.0, 0.0]));
            events.push(Event::Add(0, i as u32, vec![i as f64, 0.0]));
        }
        EventLog { events }
    }

    #[test]
    fn stages_cover_the_frames_and_end_on_hold() {
        for (frames, iters) in [(2, 0), (3, 1), (50, 1), (300, 100_000), (7, 3)] {
            let l = log(iters);
            let s = stages(frames, &l, true);
            assert_eq!(s.len(), frames);
            assert_eq!(
                s[0],
                Stage::Grow {
                    events: 0,
                    latest: 0
                }
            );
            assert_eq!(*s.last().unwrap(), Stage::Hold);
            let grown: Vec<usize> = s
                .iter()
                .filter_map(|x| match x {
                    Stage::Grow { events, .. } => Some(*events),
                    _ => None,
                })
                .collect();
            assert!(grown.windows(2).all(|w| w[0] <= w[1]));
            if frames > 5 {
                assert_eq!(
                    *grown.last().unwrap(),
                    l.events.len(),
                    "growth ends complete"
                );
            }
        }
        let d = delays_ms(300, 25.0);
        assert_eq!(d.iter().sum::<u64>(), 12_000);
        let d = delays_ms(7, 3.0);
        assert_eq!(d.iter().sum::<u64>(), 2333);
    }
}
