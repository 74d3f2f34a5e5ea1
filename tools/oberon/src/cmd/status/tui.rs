//! The full-screen terminal view of `oberon status --watch` (ratatui).

use std::time::Duration;

use ratatui::crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
use ratatui::layout::{Constraint, Layout};
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph, Row, Table};
use ratatui::{DefaultTerminal, Frame};

use super::view_state::WatchState;
use super::{age, filters, si};

pub struct Terminal {
    terminal: DefaultTerminal,
}

pub enum Key {
    Quit,
    Redraw,
    None,
}

impl Terminal {
    /// Raw mode and the alternate screen; `leave` (or a panic) restores them.
    pub fn enter() -> anyhow::Result<Self> {
        let terminal = ratatui::try_init()
            .map_err(|e| anyhow::anyhow!("status --watch: cannot set up the terminal: {e}"))?;
        Ok(Self { terminal })
    }

    pub fn leave(self) -> anyhow::Result<()> {
        drop(self.terminal);
        ratatui::try_restore()
            .map_err(|e| anyhow::anyhow!("status --watch: cannot restore the terminal: {e}"))
    }

    /// Reads the keys typed since the last call without blocking.
    pub fn poll_keys(&mut self) -> anyhow::Result<Key> {
        let mut key = Key::None;
        while event::poll(Duration::ZERO)? {
            match event::read()? {
                Event::Key(k) if k.kind == KeyEventKind::Press => {
                    let ctrl_c =
                        k.code == KeyCode::Char('c') && k.modifiers.contains(KeyModifiers::CONTROL);
                    if ctrl_c || matches!(k.code, KeyCode::Char('q') | KeyCode::Esc) {
                        return Ok(Key::Quit);
                    }
                }
                Event::Resize(..) => key = Key::Redraw,
                _ => {}
            }
        }
        Ok(key)
    }

    /// Forgets what is on the screen, so the next draw paints all of it
    /// (after a reconnection: whatever else reached the terminal is gone).
    pub fn repaint(&mut self) -> anyhow::Result<()> {
        self.terminal.clear()?;
        Ok(())
    }

    pub fn draw(&mut self, state: &WatchState) -> anyhow::Result<()> {
        self.terminal.draw(|frame| render(frame, state))?;
        Ok(())
    }
}

fn render(frame: &mut Frame, state: &WatchState) {
    let [head, table, events] = Layout::vertical([
        Constraint::Length(2),
        Constraint::Min(5),
        Constraint::Length(10),
    ])
    .areas(frame.area());
    frame.render_widget(header(state), head);
    frame.render_widget(processes(state), table);
    frame.render_widget(event_log(state, events.height.saturating_sub(2)), events);
}

fn header(state: &WatchState) -> Paragraph<'static> {
    let bold = Style::default().add_modifier(Modifier::BOLD);
    let mut first = vec![Span::styled("CommHub ", bold)];
    match &state.status {
        Some(s) => first.push(Span::raw(format!(
            "{} on {}, up {}, {} frames routed",
            s.hub_version,
            s.listen,
            age(s.now, s.started),
            s.frames_routed
        ))),
        None => first.push(Span::raw(format!("{}: waiting for HUB_STATUS", state.hub))),
    }
    if !state.connected {
        first.push(Span::styled(
            "   HUB LOST, reconnecting (the table is the last one received)",
            Style::default().fg(Color::White).bg(Color::Red),
        ));
    }
    let logs = match &state.log_file {
        Some(f) => format!("; log lines go to {f}"),
        None => String::new(),
    };
    let help = Line::from(Span::styled(
        format!("q quits; rates over 1 s (10 s in brackets){logs}"),
        Style::default().fg(Color::DarkGray),
    ));
    Paragraph::new(vec![Line::from(first), help])
}

fn processes(state: &WatchState) -> Table<'static> {
    let header = Row::new([
        "process",
        "address",
        "since",
        "sent/s",
        "recv/s",
        "B/s sent",
        "B/s recv",
        "drops",
        "queued",
        "subscriptions",
    ])
    .style(Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED));
    let rows: Vec<Row> = state
        .status
        .iter()
        .flat_map(|s| s.processes.iter().map(move |p| (s.now, p)))
        .filter(|(_, p)| p.name != state.me)
        .map(|(now, p)| {
            let name = if p.replay {
                format!("{} (replay)", p.name)
            } else {
                p.name.clone()
            };
            let style = if p.drops > 0 {
                Style::default().fg(Color::Red)
            } else {
                Style::default()
            };
            Row::new([
                name,
                p.address.clone(),
                age(now, p.since),
                format!("{} ({})", si(p.msgs_in_per_s), si(p.msgs_in_per_s_10s)),
                format!("{} ({})", si(p.msgs_out_per_s), si(p.msgs_out_per_s_10s)),
                si(p.bytes_in_per_s),
                si(p.bytes_out_per_s),
                p.drops.to_string(),
                p.queued_frames.to_string(),
                filters(p),
            ])
            .style(style)
        })
        .collect();
    let count = rows.len();
    Table::new(
        rows,
        [
            Constraint::Length(20),
            Constraint::Length(21),
            Constraint::Length(7),
            Constraint::Length(14),
            Constraint::Length(14),
            Constraint::Length(8),
            Constraint::Length(8),
            Constraint::Length(7),
            Constraint::Length(7),
            Constraint::Min(20),
        ],
    )
    .header(header)
    .block(
        Block::default()
            .borders(Borders::TOP)
            .title(format!(" {count} processes ")),
    )
}

fn event_log(state: &WatchState, lines: u16) -> Paragraph<'static> {
    let mut text: Vec<Line> = state
        .events
        .iter()
        .rev()
        .take(lines as usize)
        .map(|(at, what)| Line::from(format!("{at} {what}")))
        .collect();
    if let Some(s) = &state.status {
        for i in s.recent_incidents.iter().rev() {
            if text.len() >= lines as usize {
                break;
            }
            text.push(Line::styled(
                format!("closed {} ({}): {}", i.process, i.address, i.reason),
                Style::default().fg(Color::Yellow),
            ));
        }
    }
    Paragraph::new(text).block(
        Block::default()
            .borders(Borders::TOP)
            .title(" joins, leaves and incidents (newest first) "),
    )
}
