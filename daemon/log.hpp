#pragma once
// The daemon's one logger. Under systemd (stderr is the journal stream named by JOURNAL_STREAM)
// every call becomes one structured journal entry (MESSAGE, PRIORITY, PANEL,
// SYSLOG_IDENTIFIER=panelbridge); anywhere else it is one stderr line "<N>[panel] message", the
// syslog-prefix form journald also understands if stderr is piped into it later.
// All functions are thread-safe; write() never throws.
#include <string>
#include <string_view>

namespace pb::log {

// syslog(3) levels, so the numbers are the journal's PRIORITY= values.
enum class Priority { emerg = 0, alert, crit, err, warning, notice, info, debug };

// The panel this process serves (the unit's instance name); a journal field PANEL= so
// `journalctl PANEL=overhead` picks one panel, and a "[panel] " prefix on stderr.
void set_panel(std::string panel);

// Messages less severe than p are dropped. The start value is info, or PB_LOG_LEVEL from the
// environment (a number 0..7 or a name: emerg alert crit err warning notice info debug);
// an explicit call (e.g. from --verbose) replaces it.
void set_min_priority(Priority p);
Priority min_priority();

// Newlines inside message become spaces: one call, one line, one journal entry.
void write(Priority p, std::string_view message);

// True when stderr is the journal stream systemd connected (JOURNAL_STREAM equals stderr's
// device:inode, sd_journal_stream_fd(3)); inherited by a redirected stderr, it does not match.
bool stderr_is_journal_stream();
// True when lines go to the journal (sd_journal_send) rather than to stderr: stderr is the
// journal stream and journald's native socket exists (sd_journal_send reports success even
// when it is missing, so without this check lines would vanish).
bool journal_active();

// Re-reads PB_LOG_LEVEL and JOURNAL_STREAM (they are read once, at the first write). For tests
// and for a process that changed its stderr after the first log line.
void reinit_from_environment();

// Parses a PB_LOG_LEVEL value; false (and p unchanged) when it is neither a number 0..7 nor a
// level name.
bool parse_priority(std::string_view text, Priority& p);

inline void error(std::string_view m) { write(Priority::err, m); }
inline void warning(std::string_view m) { write(Priority::warning, m); }
inline void notice(std::string_view m) { write(Priority::notice, m); }
inline void info(std::string_view m) { write(Priority::info, m); }
inline void debug(std::string_view m) { write(Priority::debug, m); }

}  // namespace pb::log
