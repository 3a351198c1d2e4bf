// kinema — BMP388 register map: Bosch Sensortec "BMP388 Digital pressure
// sensor" datasheet BST-BMP388-DS001 (rev 1.6, 2020): §4 (global memory map and
// register descriptions), §3.11.1 (calibration coefficients table), §9
// (compensation formulas, floating point). The BMP390 shares the map (chip id 0x60).
#pragma once
#include <cstdint>

namespace kinema::bmp388 {

inline constexpr uint8_t kAddressSdoLow = 0x76;
inline constexpr uint8_t kAddressSdoHigh = 0x77;

namespace reg {
inline constexpr uint8_t kChipId = 0x00;
inline constexpr uint8_t kErrReg = 0x02;    ///< fatal_err [0], cmd_err [1], conf_err [2]
inline constexpr uint8_t kStatus = 0x03;    ///< cmd_rdy [4], drdy_press [5], drdy_temp [6]
inline constexpr uint8_t kData0 = 0x04;     ///< press xlsb, lsb, msb, temp xlsb, lsb, msb (0x04..0x09)
inline constexpr uint8_t kIntStatus = 0x11; ///< fwm_int [0], ffull_int [1], drdy [3]; cleared on read
inline constexpr uint8_t kFifoLength0 = 0x12;  ///< fifo_byte_counter [7:0]; FIFO_LENGTH_1 [0] is bit 8
inline constexpr uint8_t kFifoData = 0x14;     ///< read in a burst: frames, header first
inline constexpr uint8_t kFifoConfig1 = 0x17;  ///< fifo_mode [0], stop_on_full [1], time_en [2], press_en [3], temp_en [4]
inline constexpr uint8_t kFifoConfig2 = 0x18;  ///< fifo_subsampling [2:0], data_select [4:3]
inline constexpr uint8_t kIntCtrl = 0x19;      ///< fwtm_en [3], ffull_en [4], drdy_en [6]
inline constexpr uint8_t kPwrCtrl = 0x1B;   ///< press_en [0], temp_en [1], mode [5:4]
inline constexpr uint8_t kOsr = 0x1C;       ///< osr_p [2:0], osr_t [5:3]
inline constexpr uint8_t kOdr = 0x1D;       ///< odr_sel [4:0]: 200 Hz / 2^odr_sel
inline constexpr uint8_t kConfig = 0x1F;    ///< iir_filter [3:1]
inline constexpr uint8_t kCalib = 0x31;     ///< NVM_PAR_T1 .. NVM_PAR_P11, 0x31..0x45
inline constexpr uint8_t kCmd = 0x7E;
}  // namespace reg

inline constexpr uint8_t kChipIdBmp388 = 0x50;
inline constexpr uint8_t kChipIdBmp390 = 0x60;
inline constexpr uint8_t kCmdSoftReset = 0xB6;
inline constexpr uint8_t kCmdFifoFlush = 0xB0;
inline constexpr int kCalibBytes = 21;
inline constexpr int kDataBytes = 6;

namespace bits {
inline constexpr uint8_t kErrMask = 0x07;
inline constexpr uint8_t kStatusCmdRdy = 0x10;
inline constexpr uint8_t kStatusDrdyPress = 0x20;
inline constexpr uint8_t kPressEn = 0x01;
inline constexpr uint8_t kTempEn = 0x02;
inline constexpr uint8_t kModeNormal = 0x30;
inline constexpr int kOsrTShift = 3;
inline constexpr int kIirShift = 1;
inline constexpr uint8_t kFifoMode = 0x01;
inline constexpr uint8_t kFifoStopOnFull = 0x02;
inline constexpr uint8_t kFifoTimeEn = 0x04;
inline constexpr uint8_t kFifoPressEn = 0x08;
inline constexpr uint8_t kFifoTempEn = 0x10;
inline constexpr uint8_t kFifoDataFiltered = 0x08;  ///< data_select = 1: the IIR-filtered values, as in DATA_*
inline constexpr uint8_t kFfullEn = 0x10;
inline constexpr uint8_t kIntFfull = 0x02;
inline constexpr uint8_t kFifoLength1Mask = 0x01;
}  // namespace bits

/// FIFO (§3.6): 512 bytes of frames, each a header byte and its payload.
inline constexpr uint16_t kFifoBytes = 512;
namespace fifo {
/// Frame headers (§3.6.3): fh_mode [7:6] (0b10 sensor, 0b01 control), fh_parm [5:2].
inline constexpr uint8_t kPressTempFrame = 0x94;  ///< temperature then pressure, 3 + 3 bytes
inline constexpr uint8_t kTempFrame = 0x90;       ///< 3 bytes
inline constexpr uint8_t kPressFrame = 0x84;      ///< 3 bytes
inline constexpr uint8_t kSensorTimeFrame = 0xA0; ///< 3 bytes, after the last frame when read empty
inline constexpr uint8_t kEmptyFrame = 0x80;      ///< read past the end: nothing more
inline constexpr uint8_t kConfigChangeFrame = 0x48;  ///< 1 byte
inline constexpr uint8_t kConfigErrorFrame = 0x44;   ///< 1 byte
inline constexpr int kValueBytes = 3;
inline constexpr int kControlBytes = 1;
inline constexpr int kPressTempFrameBytes = 1 + 2 * kValueBytes;
/// Extra bytes read past FIFO_LENGTH to get the sensor-time frame.
inline constexpr int kSensorTimeFrameBytes = 1 + kValueBytes;
}  // namespace fifo

/// Fastest output rate (odr_sel 0), Hz; each step halves it.
inline constexpr float kMaxOdrHz = 200.0f;
inline constexpr int kMaxOdrSel = 0x11;
/// Measurement time in normal mode, us (§3.9.2):
/// 234 + press_en (392 + 2^osr_p 2020) + temp_en (163 + 2^osr_t 2020).
inline constexpr int64_t kMeasBaseUs = 234, kMeasPressUs = 392, kMeasTempUs = 163, kMeasPerOsrUs = 2020;
/// Temperature oversampling used: x1 (osr_t = 0), as the datasheet's use cases do (§3.5).
inline constexpr int kOsrT = 0;
/// IIR filter coefficient 3 (iir_filter = 2), §3.4.3.
inline constexpr uint8_t kIirCoef3 = 0x02;
/// Start-up after soft reset, us (§1 table: 2 ms).
inline constexpr int64_t kStartupUs = 2000;

}  // namespace kinema::bmp388
