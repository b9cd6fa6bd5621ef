// rectsample_rect: a Mitsuba 3 emitter for `rectangle` shapes whose direct-illumination
// sampling is done by rectsample (the headers unchanged).
//
//   <shape type="rectangle">
//       <emitter type="rectsample_rect">
//           <string name="method" value="sr"/>          <!-- a method of rectsample/methods.hpp that runs on packets -->
//           <rgb name="radiance" value="10"/>
//       </emitter>
//   </shape>
//
// Like Mitsuba's `area` emitter it is one-sided (emits on the side of the shape's normal,
// `flip_normals` respected) and takes `radiance` as a spectrum or texture. The methods only
// change sample_direction / pdf_direction (next-event estimation and MIS); everything else
// (eval on hit, sample_ray, sample_position, wavelengths) is the area emitter's behaviour.
//
// Variants: scalar_rgb (T = float) and llvm_ad_rgb (T = dr::DiffArray<LLVM, float>, through
// rectsample/drjit.hpp). The light's geometry is read once from the shape (and again when the
// shape's parameters change) as a rectsample::rect<float>, and broadcast per call.
#include <mitsuba/core/properties.h>
#include <mitsuba/core/spectrum.h>
#include <mitsuba/core/warp.h>
#include <mitsuba/render/emitter.h>
#include <mitsuba/render/medium.h>
#include <mitsuba/render/shape.h>
#include <mitsuba/render/texture.h>
#include <drjit/traversable_base.h>

#include <rectsample/drjit.hpp>  // value_traits for Dr.Jit arrays (integration, not library)

#include <rectsample/methods.hpp>

#include <string>

NAMESPACE_BEGIN(mitsuba)

namespace rsi {
// The methods: the registry's entries that run on packets and JIT arrays (methods.hpp), by index.
template <class F> void for_each_method(F &&f) {
    int i = 0;
    rectsample::methods::for_each([&](auto m) {
        if constexpr (decltype(m)::packets) f(m, i++);
    });
}
/// The index of the method called s, or -1.
inline int method_index(const std::string &s) {
    int found = -1;
    for_each_method([&](auto m, int i) { if (s == decltype(m)::name) found = i; });
    return found;
}
inline std::string method_name(int index) {
    std::string r = "?";
    for_each_method([&](auto m, int i) { if (i == index) r = decltype(m)::name; });
    return r;
}
inline std::string method_list() {
    std::string r;
    for_each_method([&](auto m, int i) { r += (i ? ", " : "") + std::string(decltype(m)::name); });
    return r;
}
/// f(M{}) for the method of that index.
template <class F> void visit_method(int index, F &&f) {
    for_each_method([&](auto m, int i) { if (i == index) f(m); });
}
}  // namespace rsi

template <typename Float, typename Spectrum>
class RectsampleRect final : public Emitter<Float, Spectrum> {
public:
    MI_IMPORT_BASE(Emitter, m_flags, m_shape, m_medium)
    MI_IMPORT_TYPES(Scene, Shape, Texture)

    using RFloat = Float;  // rectsample's T: float, or a Dr.Jit array in the JIT variants
    using rvec3 = rectsample::vec3<RFloat>;
    using rsample = rectsample::light_sample<RFloat>;

    RectsampleRect(const Properties &props) : Base(props) {
        if (props.has_property("to_world"))
            Throw("rectsample_rect: found a 'to_world' transformation -- the emitter inherits the "
                  "transformation of its parent rectangle shape");
        const std::string method = props.get<std::string>("method", "sr");
        m_method = rsi::method_index(method);
        if (m_method < 0)
            Throw("rectsample_rect: unknown method \"%s\" (expected one of: %s)", method, rsi::method_list());
        m_radiance = props.get_emissive_texture<Texture>("radiance", 1.f);
        m_flags = +EmitterFlags::Surface;
        if (m_radiance->is_spatially_varying())
            m_flags |= +EmitterFlags::SpatiallyVarying;
    }

    void traverse(TraversalCallback *cb) override {
        Base::traverse(cb);
        cb->put("radiance", m_radiance, ParamFlags::Differentiable);
    }

    void set_shape(Shape *shape) override {
        if (!shape || shape->shape_type() != +ShapeType::Rectangle)
            Throw("rectsample_rect: must be attached to a 'rectangle' shape (got %s); use the "
                  "'area' emitter for other shapes",
                  shape ? std::string(shape->class_name()) : std::string("no shape"));
        Base::set_shape(shape);
        update_geometry();
    }

    void parameters_changed(const std::vector<std::string> &keys) override {
        if (m_shape && (keys.empty() || string::contains(keys, "parent")))
            update_geometry();
        Base::parameters_changed(keys);
    }

    // ---- hits and emission (as Mitsuba's area emitter) -----------------------------------

    Spectrum eval(const SurfaceInteraction3f &si, Mask active) const override {
        MI_MASKED_FUNCTION(ProfilerPhase::EndpointEvaluate, active);
        const Mask front = Frame3f::cos_theta(si.wi) > 0.f;
        return depolarizer<Spectrum>(m_radiance->eval(si, active)) & (front && active);
    }

    std::pair<Ray3f, Spectrum> sample_ray(Float time, Float wavelength_sample, const Point2f &sample2,
                                          const Point2f &sample3, Mask active) const override {
        MI_MASKED_FUNCTION(ProfilerPhase::EndpointSampleRay, active);
        auto [ps, pos_weight] = sample_position(time, sample2, active);
        const Vector3f local = warp::square_to_cosine_hemisphere(sample3);
        SurfaceInteraction3f si(ps, dr::zeros<Wavelength>());
        auto [wavelength, wav_weight] = sample_wavelengths(si, wavelength_sample, active);
        si.time = time;
        si.wavelengths = wavelength;
        // cosine-weighted hemisphere: cos / pdf = pi
        const Spectrum weight = pos_weight * wav_weight * dr::Pi<ScalarFloat>;
        return { si.spawn_ray(si.to_world(local)), depolarizer<Spectrum>(weight) };
    }

    std::pair<PositionSample3f, Float> sample_position(Float time, const Point2f &sample,
                                                       Mask active) const override {
        MI_MASKED_FUNCTION(ProfilerPhase::EndpointSamplePosition, active);
        if (!m_shape)
            return { dr::zeros<PositionSample3f>(), Float(0.f) };
        PositionSample3f ps = m_shape->sample_position(time, sample, active);
        const Float weight = dr::select(active && ps.pdf > 0.f, dr::rcp(ps.pdf), Float(0.f));
        return { ps, weight };
    }

    Float pdf_position(const PositionSample3f &ps, Mask active) const override {
        if (!m_shape)
            return Float(0.f);
        return m_shape->pdf_position(ps, active);
    }

    std::pair<Wavelength, Spectrum> sample_wavelengths(const SurfaceInteraction3f &si, Float sample,
                                                       Mask active) const override {
        return m_radiance->sample_spectrum(si, math::sample_shifted<Wavelength>(sample), active);
    }

    // ---- next-event estimation: rectsample ------------------------------------------------

    std::pair<DirectionSample3f, Spectrum> sample_direction(const Interaction3f &it, const Point2f &sample,
                                                            Mask active) const override {
        MI_MASKED_FUNCTION(ProfilerPhase::EndpointSampleDirection, active);
        if (!m_shape)
            return { dr::zeros<DirectionSample3f>(), dr::zeros<Spectrum>() };

        const rectsample::rect<RFloat> light = rectsample::rect_cast<RFloat>(m_rect);
        const rvec3 p{ it.p.x(), it.p.y(), it.p.z() };
        const rectsample::vec2<RFloat> u{ sample.x(), sample.y() };
        rsample ls;
        rsi::visit_method(m_method, [&](auto m) { ls = make_sampler(m, it, light, p).sample(u); });

        DirectionSample3f ds = dr::zeros<DirectionSample3f>();
        ds.p = Point3f(ls.point.x, ls.point.y, ls.point.z);
        ds.n = Normal3f(m_normal);
        // rectsample's uv is along (edge_x, edge_y); Mitsuba's is the shape's parameterisation
        ds.uv = m_swap ? Point2f(ls.uv.y, ls.uv.x) : Point2f(ls.uv.x, ls.uv.y);
        ds.time = it.time;
        ds.delta = false;
        ds.d = Vector3f(ls.wi.x, ls.wi.y, ls.wi.z);
        ds.dist = ls.distance;
        ds.emitter = this;
        active &= Mask(ls.valid) && ls.pdf > 0.f;
        ds.pdf = dr::select(active, ls.pdf, Float(0.f));

        const SurfaceInteraction3f si(ds, it.wavelengths);
        const UnpolarizedSpectrum spec = m_radiance->eval(si, active) / dr::select(active, ds.pdf, Float(1.f));
        return { ds, depolarizer<Spectrum>(spec) & active };
    }

    Float pdf_direction(const Interaction3f &it, const DirectionSample3f &ds, Mask active) const override {
        MI_MASKED_FUNCTION(ProfilerPhase::EndpointEvaluate, active);
        if (!m_shape)
            return Float(0.f);
        active &= dr::dot(ds.d, ds.n) < 0.f;  // one-sided, as `area`
        const rectsample::rect<RFloat> light = rectsample::rect_cast<RFloat>(m_rect);
        const rvec3 p{ it.p.x(), it.p.y(), it.p.z() };
        const rvec3 wi{ ds.d.x(), ds.d.y(), ds.d.z() };
        Float pdf(0.f);
        rsi::visit_method(m_method, [&](auto m) { pdf = make_sampler(m, it, light, p).pdf(wi); });
        return dr::select(active, pdf, Float(0.f));
    }

    Spectrum eval_direction(const Interaction3f &it, const DirectionSample3f &ds, Mask active) const override {
        MI_MASKED_FUNCTION(ProfilerPhase::EndpointEvaluate, active);
        active &= dr::dot(ds.d, ds.n) < 0.f;
        const SurfaceInteraction3f si(ds, it.wavelengths);
        const UnpolarizedSpectrum spec = m_radiance->eval(si, active);
        return dr::select(active, depolarizer<Spectrum>(spec), 0.f);
    }

    ScalarBoundingBox3f bbox() const override { return m_shape ? m_shape->bbox() : ScalarBoundingBox3f(); }

    std::string to_string() const override {
        std::ostringstream oss;
        oss << "RectsampleRect[" << std::endl
            << "  method = " << rsi::method_name(m_method) << "," << std::endl
            << "  radiance = " << string::indent(m_radiance) << "," << std::endl
            << "  corner = [" << m_rect.s.x << ", " << m_rect.s.y << ", " << m_rect.s.z << "]," << std::endl
            << "  extents = [" << m_rect.lx << ", " << m_rect.ly << "]," << std::endl
            << "  normal = [" << m_rect.n.x << ", " << m_rect.n.y << ", " << m_rect.n.z << "]" << std::endl
            << "]";
        return oss.str();
    }

    MI_DECLARE_CLASS(RectsampleRect)

private:
    /// The sampler of registry entry M at it.p; the receiver's normal only where M uses it.
    template <class M>
    auto make_sampler(M, const Interaction3f &it, const rectsample::rect<RFloat> &light, const rvec3 &p) const {
        if constexpr (M::uses_normal)
            return M::template make<RFloat>(light, p, receiver_normal(it, light));
        else
            return M::template make<RFloat>(light, p, rvec3{ RFloat(0.f), RFloat(0.f), RFloat(0.f) });
    }

    /// The receiver's normal for the methods that weight by it (sr-cos). Interactions without one (media: n = 0) get the
    /// direction towards the light's centre, which keeps the sampler valid (the corner weights
    /// are clamped cosines with a floor, so any normal gives an unbiased estimator).
    rvec3 receiver_normal(const Interaction3f &it, const rectsample::rect<RFloat> &light) const {
        const rvec3 n{ it.n.x(), it.n.y(), it.n.z() };
        const rvec3 c = light.center();
        const rvec3 toward{ c.x - it.p.x(), c.y - it.p.y(), c.z - it.p.z() };
        const auto has = dr::squared_norm(it.n) > 0.f;
        return rectsample::select(has, n, toward);
    }

    /// Read the rectangle from the shape: corners at uv (0,0), (1,0), (0,1) and the emitting
    /// normal (flip_normals included), through the shape's public sample_position.
    void update_geometry() {
        auto at = [&](float u, float v, ScalarVector3f &pos, ScalarVector3f &nrm) {
            PositionSample3f ps = m_shape->sample_position(Float(0.f), Point2f(u, v), Mask(true));
            if constexpr (dr::is_jit_v<Float>) {
                dr::eval(ps.p, ps.n);
                pos = ScalarVector3f(dr::slice(ps.p.x()), dr::slice(ps.p.y()), dr::slice(ps.p.z()));
                nrm = ScalarVector3f(dr::slice(ps.n.x()), dr::slice(ps.n.y()), dr::slice(ps.n.z()));
            } else {
                pos = ScalarVector3f(ps.p.x(), ps.p.y(), ps.p.z());
                nrm = ScalarVector3f(ps.n.x(), ps.n.y(), ps.n.z());
            }
        };
        ScalarVector3f p00, p10, p01, n, unused;
        at(0.f, 0.f, p00, n);
        at(1.f, 0.f, p10, unused);
        at(0.f, 1.f, p01, unused);
        ScalarVector3f ex = p10 - p00, ey = p01 - p00;
        // rectsample emits along cross(ex, ey); Mitsuba along the shape's normal (which
        // mirroring transforms and flip_normals can turn around): swap the edges to match
        m_swap = dr::dot(dr::cross(ex, ey), n) < 0.f;
        if (m_swap)
            std::swap(ex, ey);
        using rectsample::vec3;
        const rectsample::rect_result<float> r = rectsample::make_rect<float>(
            vec3<float>{ p00.x(), p00.y(), p00.z() }, vec3<float>{ ex.x(), ex.y(), ex.z() },
            vec3<float>{ ey.x(), ey.y(), ey.z() }, rectsample::sidedness::one_sided, 1e-3f);
        if (!r)
            Throw("rectsample_rect: the shape is not a usable rectangle: %s", r.message());
        m_rect = r.value;
        m_normal = ScalarVector3f(m_rect.n.x, m_rect.n.y, m_rect.n.z);
    }

    ref<Texture> m_radiance;
    int m_method = 0;  ///< index in rsi::for_each_method
    rectsample::rect<float> m_rect{};
    ScalarVector3f m_normal{ 0.f, 0.f, 1.f };
    bool m_swap = false;

    MI_TRAVERSE_CB(Base, m_radiance)
};

NAMESPACE_END(mitsuba)

// Only the variants this plugin is built and tested for (MI_EXPORT_PLUGIN would instantiate
// all thirteen of the wheel).
extern "C" MI_EXPORT void init_plugin(std::string_view name, mitsuba::PluginRegisterFn fn) {
    using namespace mitsuba;
    fn(name, "scalar_rgb", ObjectType::Emitter, [](void *, const Properties &p) -> ref<Object> {
        return new RectsampleRect<float, Color<float, 3>>(p);
    });
#if RECTSAMPLE_MITSUBA_LLVM
    using FloatL = dr::DiffArray<JitBackend::LLVM, float>;
    fn(name, "llvm_ad_rgb", ObjectType::Emitter, [](void *, const Properties &p) -> ref<Object> {
        return new RectsampleRect<FloatL, Color<FloatL, 3>>(p);
    });
#endif
}
