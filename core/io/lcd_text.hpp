#pragma once
// What a character LCD of `columns` x `lines` shows for a text: lines are separated by '\n',
// each is cut or padded with spaces to the width, missing lines are blank, lines beyond the
// display are dropped. Characters outside printable ASCII (a HD44780's ROM has its own idea of
// 0x80..0xFF) show as spaces. The result is the whole screen, line after line, exactly
// columns x lines characters: what a MobiFlight board's kSetLcdDisplayI2C takes. Pure.
#include <string>
#include <string_view>

namespace pb {

std::string lcd_image(std::string_view text, int columns, int lines);
// One line: `text` cut or padded to the width.
std::string lcd_line(std::string_view text, int columns);

}  // namespace pb
