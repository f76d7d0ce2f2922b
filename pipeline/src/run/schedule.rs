//! How a run's cases share its threads: the costliest first, each thread taking the next when
//! it is done with one.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// `run` of every task on `pool`, the costliest (by `cost`) first, each thread taking the next
/// task when it is done with one: the run then ends on a short task, where an even split of the
/// list can leave one thread idle behind another's long tail. The results in the order of
/// `tasks`.
pub(super) fn longest_first<T: Sync, R: Send>(
    pool: &rayon::ThreadPool,
    tasks: &[T],
    cost: impl Fn(&T) -> f64,
    run: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let mut order: Vec<usize> = (0..tasks.len()).collect();
    // Stable: tasks of equal cost keep their order, realization 0 of every mode first.
    order.sort_by(|&a, &b| cost(&tasks[b]).total_cmp(&cost(&tasks[a])));
    let next = AtomicUsize::new(0);
    let done: Vec<Mutex<Option<R>>> = tasks.iter().map(|_| Mutex::new(None)).collect();
    pool.broadcast(|_| {
        while let Some(&i) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
            let result = run(&tasks[i]);
            *done[i].lock().expect("no task panics while holding it") = Some(result);
        }
    });
    done.into_iter()
        .map(|slot| {
            slot.into_inner()
                .expect("no task panicked")
                .expect("every task ran")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_costliest_tasks_run_first_and_every_task_once() {
        let costs = [3.0, 9.0, 1.0, 9.0, 5.0, 0.5, 7.0];
        let tasks: Vec<usize> = (0..costs.len()).collect();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let started = Mutex::new(Vec::new());
        let results = longest_first(
            &one,
            &tasks,
            |&t| costs[t],
            |&t| {
                started.lock().unwrap().push(t);
                10 * t
            },
        );
        // On one thread: by falling cost, ties in their order; the results in the tasks' order.
        assert_eq!(started.into_inner().unwrap(), [1, 3, 6, 4, 0, 2, 5]);
        assert_eq!(results, [0, 10, 20, 30, 40, 50, 60]);
        let many: Vec<usize> = (0..200).collect();
        for threads in [2, 3, 8] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let runs = Mutex::new(vec![0; many.len()]);
            let results = longest_first(
                &pool,
                &many,
                |&t| (t % 17) as f64,
                |&t| {
                    runs.lock().unwrap()[t] += 1;
                    t
                },
            );
            assert!(
                runs.into_inner().unwrap().iter().all(|&n| n == 1),
                "{threads} threads"
            );
            assert_eq!(results, many);
        }
    }
}
