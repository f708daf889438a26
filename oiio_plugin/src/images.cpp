// The plugin's image writer, for the formats the direct writers (dice/src/output/image_file.cpp:
// TIFF, PNG, OpenEXR) do not cover: JPEG and whatever else OIIO knows by the name; and the
// reader of every format, as float.
#include <OpenImageIO/imageio.h>

#include "plugin_impl.h"

namespace buffy_oiio {

bool oiio_write_image(const WriteJob& job, std::string& error) {
  OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
  switch (job.type) {
    case WriteJob::Type::u8: type = OIIO::TypeDesc::UINT8; break;
    case WriteJob::Type::u16: type = OIIO::TypeDesc::UINT16; break;
    case WriteJob::Type::u32: type = OIIO::TypeDesc::UINT32; break;
    case WriteJob::Type::f32: type = OIIO::TypeDesc::FLOAT; break;
  }
  auto out = OIIO::ImageOutput::create(job.format.empty() ? job.path : job.format);
  if (!out) {
    error = OIIO::geterror();
    if (error.empty()) error = "no image format for this name";
    return false;
  }
  OIIO::ImageSpec spec(job.width, job.height, job.channels, type);
  if (int(job.channel_names.size()) == job.channels) spec.channelnames = job.channel_names;
  spec.alpha_channel = job.alpha_channel;
  spec.attribute("Software", "buffy");
  if (!out->open(job.path, spec) || !out->write_image(type, job.pixels)) {
    error = out->geterror();
    out->close();
    return false;
  }
  if (!out->close()) {
    error = out->geterror();
    return false;
  }
  return true;
}

bool read_float_image(const std::string& path, OIIO::ImageBuf& buf, std::string& error) {
  buf.reset(path);
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    std::string msg = buf.geterror();
    if (msg.empty()) msg = "cannot read the image";
    error = path + ": " + msg;
    return false;
  }
  return true;
}

bool oiio_read_image(const std::string& path, ReadImage& image, std::string& error) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    error = OIIO::geterror();
    if (error.empty()) error = "cannot read the image";
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.x = spec.x;
  image.y = spec.y;
  image.full_width = spec.full_width;
  image.full_height = spec.full_height;
  image.channel_names = spec.channelnames;
  image.alpha_channel = spec.alpha_channel;
  image.format = spec.format.c_str();
  image.pixels.resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
  const bool ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data());
  if (!ok) error = in->geterror();
  in->close();
  return ok;
}

}  // namespace buffy_oiio
