//! The two queues between the page and the outside world, as plain types tested natively.
use std::cell::{Cell, RefCell};
use std::collections::VecDeque;

/// Events handled one at a time, in order. An event dispatched while another is being handled
/// (a DOM event fired by an effect, say) is queued and handled next, never dropped.
#[derive(Debug)]
pub struct Mailbox<E> {
    queue: RefCell<VecDeque<E>>,
    busy: Cell<bool>,
}

impl<E> Default for Mailbox<E> {
    fn default() -> Self {
        Mailbox { queue: RefCell::new(VecDeque::new()), busy: Cell::new(false) }
    }
}

impl<E> Mailbox<E> {
    /// Queues `event`; unless a dispatch is already under way further up the stack, handles it
    /// and everything queued meanwhile with `handle`.
    pub fn dispatch(&self, event: E, mut handle: impl FnMut(E)) {
        self.queue.borrow_mut().push_back(event);
        if self.busy.replace(true) {
            return;
        }
        loop {
            let next = self.queue.borrow_mut().pop_front();
            match next {
                Some(e) => handle(e),
                None => break,
            }
        }
        self.busy.set(false);
    }

    /// Events waiting to be handled.
    pub fn waiting(&self) -> usize {
        self.queue.borrow().len()
    }
}

/// Messages for the worker: held until it says Ready (a message posted earlier would be lost).
#[derive(Clone, Debug, Default)]
pub struct Outbox {
    ready: bool,
    held: Vec<String>,
}

impl Outbox {
    /// The message to post now, or `None` when it is held until Ready.
    pub fn send(&mut self, text: String) -> Option<String> {
        if self.ready {
            Some(text)
        } else {
            self.held.push(text);
            None
        }
    }

    /// The worker is ready: the held messages, in order, to post now.
    pub fn ready(&mut self) -> Vec<String> {
        self.ready = true;
        std::mem::take(&mut self.held)
    }

    pub fn is_ready(&self) -> bool {
        self.ready
    }
}
