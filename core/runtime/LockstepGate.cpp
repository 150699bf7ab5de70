#include "runtime/LockstepGate.h"

#include <utility>

#include "sensor/ForwardingSource.h"

namespace lasergrasp::core {

class LockstepGate::Source : public ForwardingSource {
public:
    Source(std::unique_ptr<FrameSource> inner, std::shared_ptr<LockstepGate> gate)
        : ForwardingSource(std::move(inner)), gate_(std::move(gate)) {}

    std::optional<Frame> grab() override {
        gate_->waitForPipeline();
        std::optional<Frame> frame = inner().grab();
        if (frame) gate_->frameHandedOut();
        return frame;
    }

private:
    std::shared_ptr<LockstepGate> gate_;
};

class LockstepGate::Processor : public FrameProcessor {
public:
    Processor(std::unique_ptr<FrameProcessor> inner, std::shared_ptr<LockstepGate> gate)
        : inner_(std::move(inner)), gate_(std::move(gate)) {}

    FrameResult process(const FramePtr& frame) override {
        // Released on return and on a throw alike: the worker turns a throw into an error result
        // and goes on, and so must the source.
        struct Release {
            LockstepGate& gate;
            ~Release() { gate.frameDone(); }
        } release{*gate_};
        return inner_->process(frame);
    }
    void setParameters(const ParameterSet& params) override { inner_->setParameters(params); }
    TemplateLibraries templateLibraries() const override { return inner_->templateLibraries(); }
    void addTemplateLibrary(std::shared_ptr<const TemplateLibrary> library) override {
        inner_->addTemplateLibrary(std::move(library));
    }
    void jogArm(const JogCommand& command) override { inner_->jogArm(command); }
    std::string teachGrasp() override { return inner_->teachGrasp(); }
    void executeGrasp() override { inner_->executeGrasp(); }
    void stopArm() override { inner_->stopArm(); }
    void emergencyStop(StopCause cause) override { inner_->emergencyStop(cause); }
    bool armMoving() const override { return inner_->armMoving(); }

private:
    std::unique_ptr<FrameProcessor> inner_;
    std::shared_ptr<LockstepGate> gate_;
};

std::unique_ptr<FrameSource> LockstepGate::wrap(std::unique_ptr<FrameSource> source) {
    return std::make_unique<Source>(std::move(source), shared_from_this());
}

std::unique_ptr<FrameProcessor> LockstepGate::wrap(std::unique_ptr<FrameProcessor> processor) {
    return std::make_unique<Processor>(std::move(processor), shared_from_this());
}

void LockstepGate::open() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        open_ = true;
    }
    done_.notify_all();
}

void LockstepGate::close() {
    std::lock_guard<std::mutex> lock(mutex_);
    open_ = false;
}

bool LockstepGate::isOpen() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return open_;
}

void LockstepGate::waitForPipeline() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait_for(lock, kStallTimeout, [this] { return open_ || !pending_; });
}

void LockstepGate::frameHandedOut() {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = true;
}

void LockstepGate::frameDone() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        pending_ = false;
    }
    done_.notify_all();
}

}  // namespace lasergrasp::core
